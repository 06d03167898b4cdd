"""A finished campaign's ``runs.csv`` rows as a Parquet table, with the units in the schema's metadata.

The rows are those of ``runs.csv`` (the same order, the same columns), read back with their types
(:class:`~toolkit.campaign.summary.CampaignTable`: numbers as float64 or int64, NaN where a value is missing, the
categorical columns as strings). Each field's metadata holds its ``unit`` (``m``, ``s``, ``m/s``, ``rad/s``,
``count``, ``1`` or empty for a category), and the schema's metadata ``cftc.units`` all of them as one JSON
object, with ``cftc.campaign`` the campaign's name and ``cftc.digest`` its digest. Needs the optional extra
``parquet`` (pyarrow), imported only here. Returns bytes; the CLI writes them.
"""

from __future__ import annotations

import importlib.util
import io
import json
import math

from toolkit.campaign.execution import parse_rows
from toolkit.campaign.runs import columns
from toolkit.campaign.summary import CampaignTable
from toolkit.errors import ParameterError

__all__ = ["UNITS", "column_units", "parquet_available", "runs_parquet"]

# The unit of every metric and bookkeeping column of runs.csv ("" for a category: status, outcome, ...).
UNITS = {
    "run": "1",
    "combination": "1",
    "replicate": "1",
    "seed": "1",
    "fleet_seed": "1",
    "robots": "count",
    "collisions": "count",
    "min_distance": "m",
    "completed": "",
    "makespan": "s",
    "rms_error": "m",
    "settle_time": "s",
    "final_error": "m",
    "max_abs_v": "m/s",
    "max_abs_omega": "rad/s",
    "theorem1": "",
    "outcome": "",
    "run_status": "",
    "status": "",
    "error": "",
}
# Units of the varied scenario keys, by their last part (coordination.gamma: m); others are left empty.
_KEY_UNITS = {"gamma": "m", "sample_time": "s", "duration": "s", "diameter": "m", "v_max": "m/s", "omega_max": "rad/s"}


def column_units(spec) -> dict:
    """``{column: unit}`` of a campaign's ``runs.csv``.

    Parameters
    ----------
    spec : toolkit.campaign.spec.CampaignSpec

    Returns
    -------
    dict
    """
    return {c: UNITS.get(c, _KEY_UNITS.get(c.split(".")[-1], "")) for c in columns(spec)}


def parquet_available() -> bool:
    """True when pyarrow (the extra ``parquet``) is installed.

    Returns
    -------
    bool
    """
    return importlib.util.find_spec("pyarrow") is not None


def runs_parquet(spec, csv_text: str) -> bytes:
    """The rows of a finished ``runs.csv`` as a Parquet file.

    Parameters
    ----------
    spec : toolkit.campaign.spec.CampaignSpec
        The campaign.
    csv_text : str
        The text of its ``runs.csv``.

    Returns
    -------
    bytes
        A Parquet file: one row per run, the columns of ``runs.csv``, units in the metadata.
    """
    if not parquet_available():
        raise ParameterError(
            "--format parquet: needs the optional extra parquet: pip install 'cftc[parquet]' (pyarrow)"
        )
    import pyarrow as pa
    import pyarrow.parquet as pq

    cols = columns(spec)
    table = CampaignTable(cols, parse_rows(spec, csv_text))
    units = column_units(spec)
    arrays, fields = [], []
    for c in cols:
        values = table[c]
        numeric = all(isinstance(v, int | float) and not isinstance(v, bool) for v in values)
        if numeric and all(isinstance(v, int) for v in values):
            typ, data = pa.int64(), values
        elif numeric:
            typ, data = pa.float64(), [float(v) for v in values]
        else:
            typ = pa.string()
            data = [None if isinstance(v, float) and math.isnan(v) else str(v) for v in values]
        arrays.append(pa.array(data, type=typ))
        fields.append(pa.field(c, typ, metadata={"unit": units[c]}))
    meta = {"cftc.units": json.dumps(units), "cftc.campaign": spec.name, "cftc.digest": str(spec.digest)}
    out = pa.Table.from_arrays(arrays, schema=pa.schema(fields, metadata=meta))
    buf = io.BytesIO()
    pq.write_table(out, buf)
    return buf.getvalue()
