"""``cftc falsify`` and ``cftc risk``: search the uncertain inputs for a violation; estimate its probability.

``falsify`` writes into ``-o DIR``: ``counterexample.yaml`` (the first violation as a scenario file that
``cftc simulate`` reproduces; ``closest.yaml``, the point of smallest robustness, when none was found),
``falsify.json`` (what ``--json`` prints, schema ``toolkit/schemas/falsify.json``) and ``robustness.png``.
Exit 1 when a violation was found (the check failed), 0 when none was within the budget (not a proof),
130 after Ctrl-C (what was found is written first), 2 for bad input.
"""

from __future__ import annotations

import json
import math
import sys

from toolkit.cli.common import EXIT_CHECK, EXIT_OK, _integer, _number, _out, output_dir
from toolkit.cli.progress import Phase
from toolkit.cli.staging import Staging, _commit_uninterrupted
from toolkit.errors import ParameterError

__all__ = ["add_commands", "cmd_falsify", "cmd_risk", "OWNED", "SCHEMA_VERSION"]

OWNED = ("counterexample.yaml", "closest.yaml", "falsify.json", "robustness.png")
SCHEMA_VERSION = 1


def _input_flags(p):
    p.add_argument("scenario", help="scenario YAML file or built-in name")
    p.add_argument(
        "--inputs",
        metavar="FILE.yaml",
        help="the uncertain inputs (initial_pose, robots, start_time, speed_factor, fault_onset, noise_seed); "
        "see docs/falsification.md. The flags below add to or replace its keys",
    )
    p.add_argument(
        "--initial-pose",
        nargs=3,
        type=_number("--initial-pose", nonneg=True),
        metavar=("DX", "DY", "DTHETA_DEG"),
        help="every uncertain robot's initial offset within +-DX, +-DY [m], +-DTHETA [deg] of the scenario's",
    )
    p.add_argument("--robots", help="comma-separated names of the uncertain robots (default: all)")
    p.add_argument("--start-time", type=_number("--start-time", positive=True), help="start-time jitter +- [s]")
    p.add_argument("--speed-factor", nargs=2, type=_number("--speed-factor", positive=True), metavar=("LO", "HI"))
    p.add_argument("--noise-seed", action="store_true", help="a fresh sensing-noise seed per simulation")
    p.add_argument("--objective", choices=("collision", "tube", "finish"), default="collision", help="the property")
    p.add_argument("--deadline", type=_number("--deadline", positive=True), help="t of 'finish' [s]")
    p.add_argument("--seed", type=_integer("--seed", 1, 2**31 - 1), default=1, help="seed of the search (>= 1)")
    p.add_argument("--json", action="store_true", help="print one JSON object instead of lines")
    wg = p.add_mutually_exclusive_group()
    wg.add_argument("--scheduler", metavar="ADDRESS", help="send each generation to this Dask scheduler")
    wg.add_argument("--workers", type=int, metavar="N", default=0, help="a local Dask cluster of N workers (0: here)")


def add_commands(sub):
    """Register ``cftc falsify`` and ``cftc risk`` on the CLI's subparsers."""
    f = sub.add_parser(
        "falsify",
        help="search the uncertain inputs of a scenario for a violation (exit 1 when one is found)",
        description="Minimise the robustness of a property (no collision, stays in its tube, finishes by t) "
        "over the uncertain inputs with CMA-ES (restarts), the cross-entropy method or uniform sampling; each "
        "generation is one batched call of the compiled kernel. Writes the first violation as a scenario "
        "file that `cftc simulate` reproduces.",
        epilog="Example: cftc falsify crossroad6 --initial-pose 0.03 0.03 15 --budget 500 -o out/f. Exit 1: a "
        "violation was found; 0: none in the budget (not a proof); 130: interrupted (what was found is written).",
    )
    _input_flags(f)
    f.add_argument("-o", "--output", required=True, help="output directory")
    f.add_argument("--overwrite", action="store_true", help="replace what falsify wrote in DIR before")
    f.add_argument("--budget", type=_integer("--budget", 1, 10**8), default=1000, help="at most N simulations")
    f.add_argument("--method", choices=("cma", "ce", "uniform"), default="cma", help="the search")
    f.add_argument("--population", type=_integer("--population", 2, 10**6), help="points per generation")
    f.set_defaults(func=cmd_falsify)

    r = sub.add_parser(
        "risk",
        help="estimate the probability of a violation with the inputs uniform in their box",
        description="Subset simulation (adaptive conditional sampling) or crude Monte Carlo of the probability "
        "that the property is violated, with a 95 % interval, the number of simulations and the c.o.v.",
        epilog="Example: cftc risk crossroad6 --initial-pose 0.03 0.03 15 --json",
    )
    _input_flags(r)
    r.add_argument("--method", choices=("subset", "mc"), default="subset", help="the estimator")
    r.add_argument("--n", type=_integer("--n", 10, 10**8), default=1400, help="samples per level (subset) or runs (mc)")
    r.add_argument("--p0", type=_number("--p0", positive=True), default=0.2, help="level probability (subset)")
    r.set_defaults(func=cmd_risk)


def _problem(args):
    from toolkit.falsification.inputs import input_space_from_dict
    from toolkit.falsification.search import problem_of
    from toolkit.yamlio import load_file

    spec = {}
    if args.inputs:
        spec = load_file(args.inputs, "--inputs file")
        if not isinstance(spec, dict):
            raise ParameterError(f"--inputs: {args.inputs!r} must hold a mapping of uncertain inputs")
        spec = dict(spec.get("uncertain", spec))
    if args.initial_pose is not None:
        spec["initial_pose"] = list(args.initial_pose)
    if args.robots:
        spec["robots"] = [s.strip() for s in args.robots.split(",") if s.strip()]
    if args.start_time is not None:
        spec["start_time"] = args.start_time
    if args.speed_factor is not None:
        spec["speed_factor"] = list(args.speed_factor)
    if args.noise_seed:
        spec["noise_seed"] = True
    if not spec:
        raise ParameterError("--initial-pose: no uncertain input given (--initial-pose DX DY DTHETA_DEG or --inputs)")
    where = "--inputs" if args.inputs else "--initial-pose" if len(spec) == 1 and args.initial_pose else "uncertain"
    space = input_space_from_dict(spec, where)
    if args.objective == "finish" and args.deadline is None:
        raise ParameterError("--deadline: --objective finish needs a deadline [s]")
    return problem_of(args.scenario, space, args.objective, deadline=args.deadline)


def _client(args):
    if args.workers is not None and args.workers < 0:
        raise ParameterError(f"--workers: must be >= 0, got {args.workers}")
    if not args.scheduler and not args.workers:
        return None, lambda: None
    from toolkit.cli.campaign import _campaign_client

    return _campaign_client(args)


def _finite(x):
    return float(x) if x is not None and math.isfinite(x) else None


def falsify_document(res, code, outputs, counterexample) -> dict:
    """The ``cftc falsify --json`` object (schema ``toolkit/schemas/falsify.json``)."""
    c = res.counterexample
    return {
        "command": "falsify",
        "schema_version": SCHEMA_VERSION,
        "exit_code": code,
        "falsified": res.falsified,
        "status": res.status.name.lower(),
        "message": res.message(),
        "property": res.property,
        "simulations": res.simulations,
        "best_robustness": _finite(res.best_robustness),
        "best_inputs": res.best_values,
        "best_seed": res.best_seed,
        "counterexample": counterexample,
        "collision": {"robots": list(c.robots), "time": c.time} if c is not None and c.collided else None,
        "budget": res.budget,
        "seed": res.seed,
        "method": res.method,
        "generations": res.generations,
        "restarts": res.restarts,
        "unreproduced": res.unreproduced,
        "history": [[int(s), _finite(b)] for s, b in res.history],
        "outputs": outputs,
    }


def cmd_falsify(args) -> int:
    from toolkit.falsification.search import falsify
    from toolkit.falsification.simulator import replay

    target = output_dir(args.output, command="falsify", owned=OWNED, overwrite=args.overwrite)
    problem = _problem(args)
    client, close = _client(args)
    bar = Phase(f"falsify {problem.source}", args.budget, sys.stderr)
    last = [0]

    def progress(sims, budget, best):
        bar.update(sims - last[0])
        last[0] = sims

    try:
        res = falsify(
            problem,
            budget=args.budget,
            seed=args.seed,
            method=args.method,
            population=args.population,
            client=client,
            progress=progress,
        )
    finally:
        bar.close()
        close()
    from toolkit.report import plotting

    out_dir = target.path
    stage = Staging()
    if res.falsified:
        name, doc = "counterexample.yaml", res.counterexample.scenario
    else:
        name, doc = "closest.yaml", replay(problem, res.best_point, res.best_seed).scenario
    header = f"# cftc falsify: {res.message()}\n# reproduce: cftc simulate {out_dir / name} -o DIR\n"
    import yaml

    stage.add(out_dir / name, header + yaml.safe_dump(doc, sort_keys=False))
    if res.history:
        stage.add_figure(out_dir / "robustness.png", plotting.falsification_figure(res))
    interrupted = res.status.name == "INTERRUPTED"
    code = 130 if interrupted else (EXIT_CHECK if res.falsified else EXIT_OK)
    outputs = sorted(str(p) for p in list(stage.files) + [out_dir / "falsify.json"])
    cex = str(out_dir / name) if res.falsified else None
    document = falsify_document(res, code, outputs, cex)
    text = json.dumps(document, indent=2, sort_keys=True)
    stage.add(out_dir / "falsify.json", text + "\n")
    target.clear()
    _commit_uninterrupted(stage)
    if args.json:
        _out(text)
    else:
        _out(res.message())
        _out("wrote " + ", ".join(outputs))
    if interrupted:
        print(f"cftc: interrupted: {res.simulations} simulations kept in {out_dir}", file=sys.stderr)
    return code


def cmd_risk(args) -> int:
    from toolkit.falsification.risk import risk

    problem = _problem(args)
    client, close = _client(args)
    bar = Phase(f"risk {problem.source}", None, sys.stderr)
    last = [0]

    def progress(sims, level):
        bar.update(sims - last[0])
        last[0] = sims

    try:
        res = risk(problem, method=args.method, n=args.n, p0=args.p0, seed=args.seed, client=client, progress=progress)
    finally:
        bar.close()
        close()
    if args.json:
        doc = {
            "command": "risk",
            "schema_version": SCHEMA_VERSION,
            "exit_code": 130 if res.status.name == "INTERRUPTED" else EXIT_OK,
            "status": res.status.name.lower(),
            "message": res.message(),
            "property": res.property,
            "probability": res.probability,
            "ci95": [_finite(v) for v in res.ci95],
            "simulations": res.simulations,
            "cov": _finite(res.cov),
            "cov_bound": _finite(res.cov_bound),
            "method": res.method,
            "levels": [{k: _finite(v) for k, v in lv.items()} for lv in res.levels],
        }
        _out(json.dumps(doc, indent=2, sort_keys=True))
    else:
        _out(res.message())
    return 130 if res.status.name == "INTERRUPTED" else EXIT_OK
