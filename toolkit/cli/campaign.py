"""``cftc campaign``: Monte Carlo runs and sweeps, streamed to runs.csv; the built-in studies of ``reproduce``."""

from __future__ import annotations

import json
import sys
from pathlib import Path as FsPath

import numpy as np

from toolkit.cli.common import EXIT_CHECK, EXIT_OK, _out, dumps, output_dir
from toolkit.cli.progress import Phase, phase
from toolkit.cli.staging import Staging, _commit_uninterrupted, deferred_sigint
from toolkit.errors import ParameterError
from toolkit.startup import interrupt_raised

__all__ = ["cmd_campaign", "run_builtin_studies", "OWNED", "add_command"]

#: What ``cftc campaign`` writes in its directory (``--overwrite`` clears these, and nothing else).
OWNED = ("runs.csv", "runs.parquet", "campaign.json", "summary.md", "*_rate.png", "*_distribution.png")


def _campaign_figures(stage, out_dir, result, mark=None):
    from toolkit.report import campaign_figures as plotting

    spec = result.spec
    if not spec.vary:
        return
    for metric in ("collisions", "completed"):
        if metric in spec.metrics:
            stage.add_figure(
                out_dir / f"{'collision' if metric == 'collisions' else 'completion'}_rate.png",
                plotting.campaign_rate_figure(result, metric, mark=mark),
            )
    for metric in ("min_distance", "settle_time", "max_abs_omega", "final_error"):
        if metric in spec.metrics:
            stage.add_figure(
                out_dir / f"{metric}_distribution.png", plotting.campaign_distribution_figure(result, metric)
            )


def _sample_time_note(result):
    from toolkit.campaign.summary import breakdown, predicted_sample_time_bound

    b = predicted_sample_time_bound(result.spec)
    seen = breakdown(result)
    values = sorted(float(v) for v in dict(result.spec.vary)["sample_time"])
    step = max(np.diff(values)) if len(values) > 1 else float("nan")
    text = (
        f"**Sample-time bound** (`toolkit.verify.sampling.sample_time_bound`, the exact ZOH linearisation over v_ref "
        f"in [0, {b.v_ref_range[1]:g}] m/s and omega_ref = kappa v_ref, |kappa| <= {b.kappa_max:.4g} 1/m, rest "
        f"included): T* = {b.t_star:.6g} s, reached at v_ref = {b.v_ref:g} m/s, omega_ref = {b.omega_ref:g} rad/s"
        f"{' (rest: the x_e loop x_e+ = (1 - T k_x c_x) x_e)' if b.at_rest else ''}; closed form at rest "
        f"2 / max(k_x c_x, k_theta c_theta) = {b.rest_closed_form:g} s. Observed breakdown (smallest T where a "
        f"run fails to track): {'none' if seen is None else f'{seen:g} s'}; grid step {step:g} s. "
        + (
            "The observed breakdown is within one grid step of T*."
            if seen is not None and abs(seen - b.t_star) <= step + 1e-9
            else "The observed breakdown is NOT within one grid step of T*."
        )
        + " The bound is local (linearised, references held constant at grid points): numerical evidence, "
        "not a proof for time-varying references."
    )
    return text, b, seen


def run_builtin_studies(out_dir, client=None, stage=None):
    """Run the built-in campaigns and stage ``OUT/campaigns/<name>/{runs.csv, summary.md, *.png}``.

    Returns the (uncommitted) staging area, for ``cftc reproduce`` to commit with its other files.
    """
    import toolkit.campaign as campaign

    stage = stage if stage is not None else Staging()
    base = FsPath(out_dir) / "campaigns"
    for name in campaign.builtin_campaigns():
        spec = campaign.load_campaign(name)
        with phase(f"campaign {name}", total=spec.n_runs) as bar:
            res = campaign.run(spec, client=client, on_rows=lambda rows, bar=bar: bar.update(len(rows)))
        with phase(f"campaign {name}: summary and figures"):
            extra, mark = "", None
            if name == "sample-time":
                extra, b, _ = _sample_time_note(res)
                mark = (b.t_star, "T* (linearised bound)")
            stage.add(base / name / "runs.csv", res.csv())
            stage.add(base / name / "summary.md", campaign.summary_markdown(res, extra=extra))
            _campaign_figures(stage, base / name, res, mark=mark)
    return stage


def _campaign_client(args):
    """``(client, closer)``: None in-process, an existing scheduler, or a fresh local cluster."""
    if args.scheduler:
        from distributed import Client

        try:
            client = Client(args.scheduler, timeout="10s")
        except (OSError, TimeoutError) as exc:
            raise ParameterError(f"--scheduler: cannot connect to {args.scheduler!r} ({type(exc).__name__})") from None
        return client, client.close
    n = args.workers
    if n is not None and n < 0:
        raise ParameterError(f"--workers: must be >= 0, got {n}")
    if n == 0:
        return None, lambda: None
    import logging
    import os

    from distributed import Client, LocalCluster

    # Workers' own logs (heartbeats lost while the cluster shuts down) are not the user's business.
    cluster = LocalCluster(
        n_workers=n or os.cpu_count() or 1,
        threads_per_worker=1,
        processes=True,
        dashboard_address=None,
        silence_logs=logging.CRITICAL,
    )
    client = Client(cluster)

    def close():
        client.close()
        cluster.close()

    return client, close


def cmd_campaign(args) -> int:
    import os

    import toolkit.campaign as campaign

    overwrite = getattr(args, "overwrite", False)
    if overwrite and args.resume:
        raise ParameterError("--overwrite and --resume: choose one (--resume keeps runs.csv, --overwrite clears it)")
    if getattr(args, "format", "csv") == "parquet":
        from toolkit.campaign.columnar import parquet_available

        if not parquet_available():
            raise ParameterError(
                "--format parquet: needs the optional extra parquet: pip install 'cftc[parquet]' (pyarrow)"
            )
    target = output_dir(args.output, command="campaign", owned=OWNED, overwrite=overwrite, keep=args.resume)
    out_dir = target.path
    if args.workers is not None and args.workers < 0:
        raise ParameterError(f"--workers: must be >= 0, got {args.workers}")
    spec = campaign.load_campaign(args.file)
    runs_csv, meta = out_dir / "runs.csv", out_dir / "campaign.json"
    done = [] if overwrite else _finished_runs(spec, out_dir, args.resume)
    client, close = _campaign_client(args)  # before writing anything: an unreachable scheduler is bad input
    target.clear()  # --overwrite: the earlier campaign's files go, the user's other files stay
    # campaign.json first and atomically (runs.csv never exists without it); "status": "running" marks a
    # runs.csv that is still partial, until the final commit writes "complete" (or Ctrl-C "interrupted").
    _commit_uninterrupted(_meta_stage(meta, spec, "running"))
    with deferred_sigint():  # created with its header, or not at all
        fh = open(runs_csv, "a", encoding="utf-8")
        if fh.tell() == 0:
            fh.write(campaign.format_rows(spec, [], header=True))
            fh.flush()  # at once: a campaign killed before its first batch leaves the header, not 0 bytes
            os.fsync(fh.fileno())

    def append(rows):  # streamed as they arrive: a killed campaign keeps every finished batch
        with deferred_sigint():  # a Ctrl-C never cuts a row in half
            fh.write(campaign.format_rows(spec, rows, header=False))
            fh.flush()
            os.fsync(fh.fileno())

    where = (
        "in-process"
        if client is None
        else f"{len(client.scheduler_info()['workers'])} workers at {client.scheduler.address}"
    )
    _out(f"{spec.name}: {spec.n_runs} runs ({len(done)} already done), {where}")
    running = Phase(f"campaign {spec.name}", spec.n_runs, sys.stderr)
    running.update(len(done))

    def got(rows):
        append(rows)
        running.update(len(rows))

    def interrupted():
        running.close()
        fh.close()
        close()
        kept = len(campaign.parse_rows(spec, runs_csv.read_text()))
        _commit_uninterrupted(_meta_stage(meta, spec, "interrupted", kept))
        print(
            f"cftc: interrupted: {kept} of {spec.n_runs} runs kept in {runs_csv}; "
            f"`cftc campaign {args.file} -o {args.output} --resume` runs the rest",
            file=sys.stderr,
        )
        return 130

    try:
        res = campaign.run(spec, client=client, done=done, on_rows=got)
    except KeyboardInterrupt:
        return interrupted()
    except Exception as exc:  # a cluster failure (KilledWorker, lost scheduler): what finished is on disk
        if interrupt_raised():  # a Ctrl-C that a C extension reported as another error
            return interrupted()
        running.close()
        fh.close()
        close()
        print(
            f"cftc: campaign stopped: {type(exc).__name__}: {' '.join(str(exc).split())[:200]}; "
            f"finished runs are in {runs_csv} (--resume)",
            file=sys.stderr,
        )
        return 3
    running.close()
    fh.close()
    close()
    with phase(f"campaign {spec.name}: summary and figures"):
        stage = _stage_campaign(out_dir, spec, res)
        if getattr(args, "format", "csv") == "parquet":  # the finished runs.csv rows, converted (same rows)
            from toolkit.campaign.columnar import runs_parquet

            stage.add(out_dir / "runs.parquet", runs_parquet(spec, stage.files[out_dir / "runs.csv"].decode()))
        _meta_stage(
            meta, spec, "complete" if res.status is campaign.CampaignStatus.COMPLETE else "partial", stage=stage
        )
        _commit_uninterrupted(stage)
    st = res.stats
    _out(
        f"{spec.name}: {res.status.value}; {st['ran']} runs in {st['seconds']:.2f} s "
        f"({st['runs_per_s'] or 0:.1f} runs/s, batches of {st['batch']}), {res.errors} raised"
    )
    _out("wrote " + ", ".join(str(p) for p in stage.files))
    return EXIT_OK if res.status is campaign.CampaignStatus.COMPLETE else EXIT_CHECK


def _meta_stage(meta, spec, status, kept=None, stage=None):
    """Stage campaign.json: the campaign's identity and whether runs.csv is complete (``status``)."""
    doc = {"name": spec.name, "source": spec.source, "digest": spec.digest, "runs": spec.n_runs, "status": status}
    if kept is not None:
        doc["kept"] = kept
    stage = stage if stage is not None else Staging()
    stage.add(meta, dumps(doc, indent=2, sort_keys=True) + "\n")
    return stage


def _finished_runs(spec, out_dir, resume):
    """The rows of ``DIR/runs.csv`` already finished (``--resume``), after checking they are this campaign's."""
    import toolkit.campaign as campaign
    from toolkit.errors import FileFormatError

    runs_csv, meta = out_dir / "runs.csv", out_dir / "campaign.json"
    done = []
    if runs_csv.exists():
        if not resume:
            raise FileFormatError(
                f"-o: {str(out_dir)!r} already holds runs.csv (--resume continues it, --overwrite replaces it)"
            )
        try:
            old = json.loads(meta.read_text()).get("digest") if meta.is_file() else None
        except (ValueError, AttributeError, OSError):
            old = None  # unreadable: treated as another campaign's
        if old != spec.digest:
            raise FileFormatError(
                f"--resume: {runs_csv} is from another campaign (digest {old}, this file {spec.digest})"
            )
        from toolkit.yamlio import read_bytes

        text = read_bytes(runs_csv, "runs.csv", limit=2**36).decode("utf-8", errors="replace")  # no FIFO, no device
        done = campaign.parse_rows(spec, text)
        keep = text[: text.rfind("\n") + 1] if not text.endswith("\n") else text
        if keep != text:
            runs_csv.write_text(keep)  # drop a line cut off when the previous run was killed
    return done


def _stage_campaign(out_dir, spec, res):
    """Stage a finished campaign's runs.csv (canonical order), summary.md and figures."""
    import toolkit.campaign as campaign

    stage = Staging()
    stage.add(out_dir / "runs.csv", res.csv())  # canonical order: identical bytes for any worker count and resumes
    extra, mark = "", None
    if "sample_time" in dict(spec.vary) and "completed" in spec.metrics:
        extra, b, _ = _sample_time_note(res)
        mark = (b.t_star, "T* (linearised bound)")
    stage.add(out_dir / "summary.md", campaign.summary_markdown(res, extra=extra))
    _campaign_figures(stage, out_dir, res, mark=mark)
    return stage


def add_command(sub):
    """Register ``cftc campaign`` on the CLI's subparsers."""

    cp = sub.add_parser(
        "campaign",
        help="Monte Carlo runs and parameter sweeps of a scenario, locally or on a Dask cluster",
        description="Run every combination of a campaign file's varied keys times its seeds; stream "
        "DIR/runs.csv as runs finish; write DIR/summary.md (means, quantiles, Wilson "
        "intervals) and figures. Default: a local Dask cluster of this machine.",
        epilog="Example: cftc campaign gamma-noise -o out/gn; on a cluster: cftc campaign FILE -o DIR "
        "--scheduler tcp://host:8786. Built-ins: sample-time, gamma-noise, gains.",
    )
    cp.add_argument("file", help="campaign YAML file or built-in name")
    cp.add_argument("-o", "--output", required=True, help="output directory")
    wg = cp.add_mutually_exclusive_group()
    wg.add_argument("--scheduler", metavar="ADDRESS", help="an existing Dask scheduler (tcp://host:8786)")
    wg.add_argument(
        "--workers",
        type=int,
        metavar="N",
        help="worker processes of the local cluster (default: one per core; 0: in this process)",
    )
    ow = cp.add_mutually_exclusive_group()
    ow.add_argument("--resume", action="store_true", help="keep DIR/runs.csv and run only the missing runs")
    ow.add_argument(
        "--overwrite",
        action="store_true",
        help="DIR may hold an earlier campaign: its files (runs.csv, campaign.json, summary.md, figures) are "
        "removed first; other files stay. Without it a non-empty DIR is refused",
    )
    cp.add_argument(
        "--format",
        choices=("csv", "parquet"),
        default="csv",
        help="parquet: also write DIR/runs.parquet, the rows of runs.csv with their types and units in the schema's "
        "metadata (needs the extra parquet: pyarrow)",
    )
    cp.set_defaults(func=cmd_campaign)
