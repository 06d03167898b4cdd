"""Reports: claims and results turned into Markdown, HTML (MathML) and JSON, and the figures.

The last stage before the command line. Numerics never print or plot: the report modules turn
result objects into deterministic text (:mod:`~toolkit.report.theorem1` the proof of Theorem 1,
:mod:`~toolkit.report.experiments` the paper's experiments and the proof map,
:mod:`~toolkit.report.comparison` the comparison with the baseline laws), and
:mod:`~toolkit.report.plotting` (matplotlib, imported lazily) draws them. The CLI writes the files.
"""

from toolkit.faces import lazy_exports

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

__getattr__, __dir__ = lazy_exports(
    __name__,
    {
        "comparison_markdown": "toolkit.report.comparison",
        "PROOF_MAP_CLAIMS": "toolkit.report.experiments",
        "experiments_reproduced": "toolkit.report.experiments",
        "experiments_summary": "toolkit.report.experiments",
        "proof_map_markdown": "toolkit.report.experiments",
        "tex_to_mathml": "toolkit.report.mathml",
        "tex_to_text": "toolkit.report.mathml",
        "VERDICT_MARK": "toolkit.report.theorem1",
        "baseline_descriptions": "toolkit.report.theorem1",
        "subject_descriptions": "toolkit.report.theorem1",
        "theorem1_html": "toolkit.report.theorem1",
        "theorem1_json": "toolkit.report.theorem1",
        "theorem1_markdown": "toolkit.report.theorem1",
        "user_subject_description": "toolkit.report.theorem1",
    },
)
