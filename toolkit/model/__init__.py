"""The model: the math namespaces, the unicycle, the saturation and penalty functions.

The bottom of the pipeline. :mod:`~toolkit.model.ops` gives the three math namespaces (NumPy, SymPy,
CasADi) that every law is written against; :mod:`~toolkit.model.unicycle` the kinematics (1), the
exact zero-order-hold step, the error transform (3) and the error dynamics (4);
:mod:`~toolkit.model.shaping` the saturation families (10a,b), the penalty (12) and the membership
checks for S (9) and P_gamma (11). Nothing here imports another stage.
"""
