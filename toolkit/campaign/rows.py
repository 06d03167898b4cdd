"""Campaign rows: the ``runs.csv`` cells and lines, the typed table, and the result of a campaign.

Below :mod:`~toolkit.campaign.execution` (which produces rows) and :mod:`~toolkit.campaign.summary` (which
turns them into statistics), so that neither imports the other.
"""

from __future__ import annotations

import csv
import io
import json
import math
from dataclasses import dataclass, field
from enum import Enum

import numpy as np

from toolkit.campaign.runs import columns
from toolkit.campaign.spec import CampaignError, CampaignSpec

__all__ = ["CampaignResult", "CampaignStatus", "CampaignTable", "format_rows", "parse_rows"]


def _cell(v) -> str:
    if isinstance(v, bool):
        return "1" if v else "0"
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    if isinstance(v, (float, np.floating)):
        v = float(v)
        if math.isnan(v):
            return ""
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        # 12 significant digits: identical on every worker, and robust to last-bit libm differences across machines.
        return format(v, ".12g")
    if isinstance(v, (list, dict)):
        return json.dumps(v, sort_keys=True)
    return str(v)


def format_rows(spec: CampaignSpec, rows, header: bool = True) -> str:
    """Rows as CSV text (``\\n`` line ends), in the given order.

    Parameters
    ----------
    spec : CampaignSpec
        The validated campaign.
    rows : iterable of dict
        Rows keyed by the columns of :func:`~toolkit.campaign.spec.columns` (as :func:`run_batch` returns them).
    header : bool
        Whether to start with the header line (False: lines to append to an existing ``runs.csv``).

    Returns
    -------
    str
        The CSV text, one line per row.
    """
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=columns(spec), lineterminator="\n")
    if header:
        w.writeheader()
    w.writerows(rows)
    return buf.getvalue()


def parse_rows(spec: CampaignSpec, text: str) -> list[dict]:
    """Rows of a (possibly cut-off) ``runs.csv``; raises if its header is not this campaign's.

    Parameters
    ----------
    spec : CampaignSpec
        The validated campaign.
    text : str
        The file's text; a last line without its line end (a writer killed mid-line) is dropped, as is any
        line with the wrong number of cells.

    Returns
    -------
    list of dict
        One row per complete line, column name to cell (str); empty for an empty file.

    Raises
    ------
    CampaignError
        The header is not ``columns(spec)``.
    """
    if not text.endswith("\n"):
        text = text[: text.rfind("\n") + 1]  # a line cut by a killed writer is not a row
    lines = list(csv.reader(io.StringIO(text)))
    if not lines:
        return []
    cols = columns(spec)
    if lines[0] != cols:
        raise CampaignError(f"runs.csv: header {','.join(lines[0])!r} is not this campaign's")
    return [dict(zip(cols, ln)) for ln in lines[1:] if len(ln) == len(cols)]


# ------------------------------------------------------------------ the typed table
def _typed(values: list):
    """A column of runs.csv strings as numbers where every value is one: ints, else floats (empty: NaN)."""
    present = [v for v in values if v != ""]
    try:
        if present and all(str(int(v)) == v for v in present) and len(present) == len(values):
            return [int(v) for v in values]
    except ValueError:
        pass
    try:
        if present:
            return [float(v) if v != "" else math.nan for v in values]
    except ValueError:
        pass
    return list(values)


class CampaignTable:
    """The rows of a campaign with typed columns: numbers as numbers (NaN where a value is missing).

    ``table["min_distance"]`` is a column (a list), ``table[0]`` a row (a dict), iteration gives the rows;
    :meth:`to_pandas` and :meth:`to_xarray` convert where those libraries are installed.

    Parameters
    ----------
    columns : sequence of str
        The column names, in order (``runs.csv``'s header).
    rows : sequence of dict
        The rows, column name to cell (str, as in ``runs.csv``); a column whose every cell is a number
        becomes ints, else floats (an empty cell: NaN), else it stays strings. Units are those of the
        metrics (``cftc campaign``'s summary.md): distances and errors [m], times [s].
    """

    def __init__(self, columns, rows):
        self.columns = tuple(columns)
        self._data = {c: _typed([r[c] for r in rows]) for c in self.columns}
        self._n = len(rows)

    def __len__(self) -> int:
        return self._n

    def __getitem__(self, key):
        if isinstance(key, str):
            return list(self._data[key])
        return {c: self._data[c][key] for c in self.columns}

    def __iter__(self):
        return (self[i] for i in range(self._n))

    def __repr__(self) -> str:
        return f"CampaignTable({self._n} runs x {len(self.columns)} columns: {', '.join(self.columns[:8])}" + (
            ", ...)" if len(self.columns) > 8 else ")"
        )

    def to_pandas(self):
        """A pandas DataFrame (``pip install pandas``)."""
        try:
            import pandas as pd
        except ImportError:
            raise ImportError("CampaignTable.to_pandas needs pandas: pip install pandas") from None
        return pd.DataFrame({c: self._data[c] for c in self.columns}, columns=list(self.columns))

    def to_xarray(self):
        """An xarray Dataset with dimension ``run`` (``pip install xarray``)."""
        try:
            import xarray as xr
        except ImportError:
            raise ImportError("CampaignTable.to_xarray needs xarray: pip install xarray") from None
        run = self._data.get("run", list(range(self._n)))
        data = {c: ("run", np.asarray(self._data[c])) for c in self.columns if c != "run"}
        return xr.Dataset(data, coords={"run": run})


# ------------------------------------------------------------------ the result
class CampaignStatus(str, Enum):
    """Whether every run finished; the value is the user's message."""

    COMPLETE = "every run finished"
    PARTIAL = "interrupted: some runs are missing (run again with --resume)"


@dataclass(frozen=True)
class CampaignResult:
    """The rows of a campaign (sorted by run index) and how it ran.

    Attributes
    ----------
    spec : CampaignSpec
        The campaign that ran.
    rows : tuple of dict
        The ``runs.csv`` rows, column name to cell (str), sorted by ``run``; those of ``--resume`` included.
    status : CampaignStatus
        COMPLETE when every run has a row, PARTIAL when interrupted.
    stats : dict
        How it ran: ``runs`` (total), ``ran`` (this call), ``seconds`` [s] (wall clock), ``batch`` (runs per
        task), ``runs_per_s`` [1/s] (None when no time passed).
    """

    spec: CampaignSpec
    rows: tuple
    status: CampaignStatus
    stats: dict = field(default_factory=dict)

    @property
    def table(self):
        """The rows with typed columns (:class:`CampaignTable`; ``.to_pandas()``)."""
        return CampaignTable(columns(self.spec), self.rows)

    def __repr__(self) -> str:
        return (
            f"CampaignResult({self.spec.name!r}: {len(self.rows)} of {self.spec.n_runs} runs, "
            f"{self.errors} raised, {self.status.name.lower()})"
        )

    @property
    def errors(self) -> int:
        return sum(r["status"] == "error" for r in self.rows)

    def csv(self) -> str:
        return format_rows(self.spec, self.rows)
