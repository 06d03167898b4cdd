"""Reports: claims and results turned into Markdown, HTML (MathML) and JSON, and the figures.

The last stage before the command line. Numerics never print or plot: the report modules turn
result objects into deterministic text (:mod:`~toolkit.report.theorem1` the proof of Theorem 1,
:mod:`~toolkit.report.experiments` the paper's experiments and the proof map,
:mod:`~toolkit.report.comparison` the comparison with the baseline laws), and
:mod:`~toolkit.report.plotting` (matplotlib, imported lazily) draws them. The CLI writes the files.
"""

from toolkit.report.comparison import comparison_markdown
from toolkit.report.experiments import PROOF_MAP_CLAIMS, experiments_reproduced, experiments_summary, proof_map_markdown
from toolkit.report.mathml import tex_to_mathml, tex_to_text
from toolkit.report.theorem1 import (
    VERDICT_MARK,
    baseline_descriptions,
    subject_descriptions,
    theorem1_html,
    theorem1_json,
    theorem1_markdown,
    user_subject_description,
)

__all__ = [
    "theorem1_markdown",
    "theorem1_html",
    "theorem1_json",
    "VERDICT_MARK",
    "experiments_summary",
    "experiments_reproduced",
    "subject_descriptions",
    "baseline_descriptions",
    "user_subject_description",
    "comparison_markdown",
    "proof_map_markdown",
    "tex_to_mathml",
    "tex_to_text",
    "PROOF_MAP_CLAIMS",
]
