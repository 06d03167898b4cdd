"""Sphinx configuration of the cftc documentation.

Build: ``sphinx-build -W --keep-going -b html docs OUT`` (warnings are errors; ``tests/test_docs.py`` runs it).
The file-format pages and the API pages are filled at build time by ``_ext/cftc_docs.py`` from the code
itself (the text ``cftc schema`` prints, the modules of each stage package), so they cannot drift.
"""

import pathlib
import sys

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(pathlib.Path(__file__).parent / "_ext"))

project = "cftc"
author = "the cftc authors"
copyright = "2026, the cftc authors"  # noqa: A001 (Sphinx's name)
release = version = "0.1.0"

extensions = [
    "myst_parser",
    "numpydoc",
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "cftc_docs",
]

source_suffix = {".md": "markdown", ".rst": "restructuredtext"}
root_doc = "index"
exclude_patterns = ["_build", "_ext"]

# Markdown pages: $...$ and $$...$$ math (MathJax), ::: fences, headings as link targets.
myst_enable_extensions = ["dollarmath", "colon_fence", "deflist"]
myst_heading_anchors = 3

# The API reference: members in source order; type hints are in the signatures' docstrings
# (numpydoc "Parameters" sections with units), not repeated from the annotations.
# (``_ext/cftc_docs.py`` writes ``:members:`` where they belong: modules, not the re-exports of packages, which
# get an autosummary table linking to the module that defines each.)
autodoc_default_options = {"member-order": "bysource"}
autodoc_typehints = "none"
# Document this project's code: a method without a docstring (pytest hooks) does not borrow its base's.
autodoc_inherit_docstrings = False
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False

# Cross-references to names the API pages do not document (NumPy, SymPy types in signatures) stay plain text.
nitpicky = False

html_theme = "alabaster"
html_title = "cftc"
html_theme_options = {
    "description": "Collision-free tracking control of unicycle fleets, with proofs that check the code",
    "page_width": "1180px",
    "sidebar_width": "250px",
    "fixed_sidebar": True,
    "show_relbars": True,
}
html_sidebars = {"**": ["about.html", "navigation.html", "relations.html", "searchbox.html"]}
