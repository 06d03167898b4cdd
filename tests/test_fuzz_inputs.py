"""Structured fuzzing of every input file (issue 33): the YAML loader, scenario, path, campaign and trajectory
files, mutated by Hypothesis. The contract: exit 0, 1 or 2 (a ToolkitError for the APIs), never 3; never a hang
(an alarm of ``LIMIT_S`` per example); never more than ``LIMIT_BYTES`` allocated (tracemalloc's peak).

The quick profile runs in CI (about 30 s in all, examples derandomised so a failure reproduces); the slow one
(``-m slow``, or ``CFTC_FUZZ_EXAMPLES=N``) runs N examples a target from a random seed.
"""

import contextlib
import copy
import io
import os
import signal
import time
import tracemalloc
from importlib import resources

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from toolkit import yamlio
from toolkit.cli import main
from toolkit.errors import FileFormatError, ToolkitError

LIMIT_S = 5.0
LIMIT_BYTES = 500 * 2**20
QUICK = int(os.environ.get("CFTC_FUZZ_QUICK", "60"))
LONG = int(os.environ.get("CFTC_FUZZ_EXAMPLES", "100"))  # the long run once: CFTC_FUZZ_EXAMPLES=3000
STATS: dict = {}


class _Hang(BaseException):  # not an Exception: the CLI's last-resort handler must not turn it into exit 3
    pass


def _alarm(*_):
    raise _Hang


@contextlib.contextmanager
def _bounded(target):
    """Fail on a hang (SIGALRM after LIMIT_S) or a peak allocation over LIMIT_BYTES; count the example."""
    old = signal.signal(signal.SIGALRM, _alarm)
    tracemalloc.start()
    t0 = time.perf_counter()
    signal.setitimer(signal.ITIMER_REAL, LIMIT_S)
    try:
        yield
    except _Hang:
        pytest.fail(f"{target}: no answer within {LIMIT_S} s")
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)
        _, peak = tracemalloc.get_traced_memory()
        tracemalloc.stop()
        s = STATS.setdefault(target, {"examples": 0, "seconds": 0.0, "peak_bytes": 0, "slowest_s": 0.0})
        dt = time.perf_counter() - t0
        s["examples"] += 1
        s["seconds"] += dt
        s["slowest_s"] = max(s["slowest_s"], dt)
        s["peak_bytes"] = max(s["peak_bytes"], peak)
    assert peak <= LIMIT_BYTES, f"{target}: {peak / 2**20:.0f} MiB allocated"


def _cli(argv) -> int:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(argv)
    assert code in (0, 1, 2), f"exit {code}: {err.getvalue()[:300]}"
    if code == 2:
        assert len(err.getvalue().strip().splitlines()) == 1, err.getvalue()[:300]
    return code


# ---------------------------------------------------------------- strategies
_odd = st.sampled_from(
    [1e308, -1e308, 1e-300, -0.0, 10**400, 2**63, "", "1e400", ".inf", "x" * 300, "\x00", "..", "/dev/zero"]
)
_leaf = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(-(10**6), 10**6),
    st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=12),
    _odd,
)
_value = st.recursive(
    _leaf, lambda ch: st.lists(ch, max_size=4) | st.dictionaries(st.text(max_size=8), ch, max_size=3), max_leaves=8
)


def _positions(node, path=()):
    yield path
    if isinstance(node, dict):
        for k, v in node.items():
            yield from _positions(v, (*path, k))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from _positions(v, (*path, i))


@st.composite
def _mutated(draw, base):
    """``base`` with 1-3 edits: a value replaced, a key deleted, or an unknown key added."""
    raw = copy.deepcopy(base)
    for _ in range(draw(st.integers(1, 3))):
        spots = list(_positions(raw))[1:]
        path = draw(st.sampled_from(spots)) if spots else ()
        parent = raw
        for p in path[:-1]:
            parent = parent[p]
        op = draw(st.sampled_from(["replace", "replace", "delete", "add"]))
        if not path:
            break
        if op == "replace":
            parent[path[-1]] = draw(_value)
        elif op == "delete":
            del parent[path[-1]]
        elif isinstance(parent, dict):
            parent[draw(st.text(min_size=1, max_size=8))] = draw(_value)
    return raw


def _builtin(name):
    return yamlio.loads((resources.files("toolkit.scenarios") / "builtin" / f"{name}.yaml").read_text())


SCENARIO = _builtin("paper-exp2")
SCENARIO["duration"] = 20  # the analysis of a shorter run: more examples in the time
PATH = {
    "start": [0, 0, 0],
    "segments": [
        {"line": 0.5},
        {"arc": {"radius": 0.3, "angle": 90}},
        {"turn": {"angle": 45}},
        {"clothoid": {"length": 0.4, "curvature": [0, 2]}},
    ],
    "smooth": 0.05,
}
CAMPAIGN = {
    "name": "f",
    "scenario": "paper-exp2",
    "vary": {"coordination.gamma": [0.05, 0.1]},
    "seeds": 2,
    "perturb": {"initial_pose": [0.01, 0.01, 5]},
    "metrics": ["collisions", "min_distance"],
    "engine": "fleet",
}
_TOKENS = [
    "a: ",
    "b: ",
    "&x ",
    "*x ",
    "&y ",
    "*y ",
    "[",
    "]",
    "{",
    "}",
    ", ",
    "\n",
    "- ",
    "  ",
    "!!str ",
    "!!float ",
    "<<: ",
    "? ",
    "1e400",
    "5e-1",
    "'q'",
    '"\\x00"',
    "1" * 5000,
    "~",
    "---\n",
    "%YAML 1.1\n",
    "a: 1\na: 2\n",
    ": ",
    "#c\n",
    "|\n  t\n",
    "\t",
    "\ufeff",
]


def _write_yaml(tmp_path, name, data):
    f = tmp_path / name
    try:
        f.write_text(yaml.safe_dump(data, allow_unicode=True))
    except (yaml.YAMLError, UnicodeEncodeError):  # a value PyYAML cannot write (a lone surrogate): not an input
        return None
    return f


# ---------------------------------------------------------------- targets
def _yaml_loader(text):
    with _bounded("yaml loader"):
        try:
            yamlio.loads(text)
        except FileFormatError as exc:
            assert len(str(exc).splitlines()) == 1


def _scenario(tmp_path, raw):
    f = _write_yaml(tmp_path, "s.yaml", raw)
    if f is not None:
        with _bounded("scenario file"):
            _cli(["check", str(f)])


def _path(tmp_path, raw):
    f = _write_yaml(tmp_path, "p.yaml", raw)
    if f is not None:
        with _bounded("path file"):
            _cli(["profile", str(f), "--v-max", "0.1", "--omega-max", "2", "--a-max", "0.5", "--json"])


def _campaign(tmp_path, raw):
    from toolkit.campaign import load_campaign

    f = _write_yaml(tmp_path, "c.yaml", raw)
    if f is not None:
        with _bounded("campaign file"):
            try:
                load_campaign(str(f))  # validation of every combination; running is the simulator's business
            except ToolkitError as exc:
                assert len(str(exc)) < 1200


def _trajectory(tmp_path, rows):
    (tmp_path / "t.csv").write_text(rows)
    raw = {"duration": 5, "robots": [{"name": "a", "trajectory": {"file": "t.csv"}}]}
    f = _write_yaml(tmp_path, "tr.yaml", raw)
    with _bounded("trajectory file"):
        _cli(["check", str(f)])


_num_cell = st.one_of(st.floats(-10, 10, allow_nan=False).map(lambda x: f"{x:.6g}"), _leaf.map(str))
_csv = st.tuples(
    st.sampled_from(["t,x,y,theta", "t,v,omega", "t,x,y", "x,y,t,theta", ""]),
    st.lists(st.lists(_num_cell, min_size=2, max_size=5).map(",".join), max_size=12),
).map(lambda hr: "\n".join([hr[0], *hr[1]]) + "\n")
_monotone = st.lists(st.floats(0.001, 0.2), min_size=2, max_size=30).map(
    lambda dts: (
        "t,x,y,theta\n" + "".join(f"{sum(dts[:i]):.6g},{0.05 * sum(dts[:i]):.6g},0,0\n" for i in range(len(dts)))
    )
)


def _settings(n, derandomize):
    return settings(
        max_examples=n,
        deadline=None,
        database=None,
        derandomize=derandomize,
        suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture, HealthCheck.filter_too_much],
    )


def _suite(n, derandomize):
    s = _settings(n, derandomize)
    return {
        "yaml": s(
            given(st.lists(st.sampled_from(_TOKENS), max_size=30).map("".join))(
                lambda tmp_path, text: _yaml_loader(text)
            )
        ),
        "scenario": s(given(_mutated(SCENARIO))(_scenario)),
        "path": s(given(_mutated(PATH))(_path)),
        "campaign": s(given(_mutated(CAMPAIGN))(_campaign)),
        "trajectory": s(given(st.one_of(_csv, _monotone))(_trajectory)),
    }


@pytest.fixture(scope="module", autouse=True)
def _warm(tmp_path_factory):
    """One unmutated example of each target first: imports and first-call compilation are not the input's time."""
    from toolkit.campaign import load_campaign

    d = tmp_path_factory.mktemp("warm")
    _cli(["check", str(_write_yaml(d, "s.yaml", SCENARIO))])
    _cli(["profile", str(_write_yaml(d, "p.yaml", PATH)), "--v-max", "0.1", "--omega-max", "2", "--json"])
    load_campaign(str(_write_yaml(d, "c.yaml", CAMPAIGN)))


@pytest.mark.parametrize(
    "target",
    # the three whose examples run a simulation, a check or a profile are slow (3-5 s each); the long fuzz runs all five
    ["yaml", pytest.param("scenario", marks=pytest.mark.slow), pytest.param("path", marks=pytest.mark.slow), "campaign"]
    + [pytest.param("trajectory", marks=pytest.mark.slow)],
)
def test_fuzz_quick(tmp_path, target):
    _suite(QUICK if target != "yaml" else 10 * QUICK, derandomize=True)[target](tmp_path)


@pytest.mark.slow
@pytest.mark.parametrize("target", ["yaml", "scenario", "path", "campaign", "trajectory"])
def test_fuzz_long(tmp_path, target):
    t0 = time.perf_counter()
    _suite(LONG if target != "yaml" else 10 * LONG, derandomize=False)[target](tmp_path)
    s = next(
        iter(
            v
            for k, v in STATS.items()
            if k.startswith(
                {
                    "yaml": "yaml",
                    "scenario": "scenario",
                    "path": "path",
                    "campaign": "campaign",
                    "trajectory": "trajectory",
                }[target]
            )
        ),
        {},
    )
    print(f"\nfuzz {target}: {s} in {time.perf_counter() - t0:.1f} s")
