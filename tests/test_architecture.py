"""The architecture's rules, as tests: who imports what, who prints, what is documented."""

import ast
import inspect
import pathlib

import toolkit

PKG = pathlib.Path(toolkit.__file__).parent
CLI_PKG = PKG / "cli"
# The files of the toolkit/cli package and ``python -m toolkit``, relative to the toolkit package: ``cli/bench.py``
# may print, ``bench.py`` may not.
CLI = {p.relative_to(PKG).as_posix() for p in CLI_PKG.glob("*.py")} | {"__main__.py"}
# Front ends like the CLI: the assertion API and the pytest plugin run the derivations too (they do not print).
# The figure modules: the only library modules that may import matplotlib (lazily).
PLOTTING = {"report/plotting.py", "report/animation.py"}
FRONT_ENDS = {"testing/assertions.py", "testing/plugin.py"}


def modules():
    return [p for p in PKG.rglob("*.py")]


def rel(p):
    return p.relative_to(PKG).as_posix()


def imported_names(path):
    tree = ast.parse(path.read_text())
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out |= {a.name.split(".")[0] for a in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            out.add(node.module.split(".")[0])
    return out


def test_only_the_cli_imports_the_derivations():
    offenders = [rel(p) for p in modules() if "derivations" in imported_names(p) and rel(p) not in CLI | FRONT_ENDS]
    assert offenders == []


def test_matplotlib_only_in_the_plotting_module_and_the_cli():
    offenders = [rel(p) for p in modules() if "matplotlib" in imported_names(p) and rel(p) not in CLI | PLOTTING]
    assert offenders == []


def test_only_the_cli_prints():
    offenders = []
    for p in modules():
        if rel(p) in CLI:
            continue
        for node in ast.walk(ast.parse(p.read_text())):
            if isinstance(node, ast.Call) and getattr(node.func, "id", None) == "print":
                offenders.append(f"{rel(p)}:{node.lineno}")
    assert offenders == []


def test_every_public_name_is_exported_and_documented():
    for name in toolkit.__all__:
        obj = getattr(toolkit, name)
        if inspect.isclass(obj) or inspect.isfunction(obj):
            assert inspect.getdoc(obj), f"toolkit.{name} has no docstring"


def test_every_module_has_a_docstring():
    for p in modules():
        assert ast.get_docstring(ast.parse(p.read_text())), f"{p} has no module docstring"


def cli_import_graph():
    """``{module: set of toolkit.cli modules it imports}`` for the files of toolkit/cli, from their ASTs.

    Every import counts, at module level or inside a function: a lazy import is still a dependency.
    """
    names = {p.stem for p in CLI_PKG.glob("*.py")}
    graph = {}
    for p in CLI_PKG.glob("*.py"):
        deps = set()
        for node in ast.walk(ast.parse(p.read_text())):
            if isinstance(node, ast.ImportFrom):
                if node.level == 1:  # from .x import ..., from . import x, y
                    deps |= {node.module.split(".")[0]} if node.module else {a.name for a in node.names}
                elif node.level == 2 and node.module and node.module.split(".")[0] == "cli":  # from ..cli.x
                    parts = node.module.split(".")
                    deps |= {parts[1]} if len(parts) > 1 else {a.name for a in node.names}
                elif node.level == 0 and node.module and node.module.startswith("toolkit.cli"):
                    parts = node.module.split(".")
                    deps |= {parts[2]} if len(parts) > 2 else {a.name for a in node.names}
            elif isinstance(node, ast.Import):
                deps |= {a.name.split(".")[2] for a in node.names if a.name.startswith("toolkit.cli.")}
        graph[p.stem] = deps & names
    return graph


def _cycle(graph):
    """A cycle of the directed graph as a list of nodes, or None (depth-first search, three colours)."""
    colour, stack = dict.fromkeys(graph, 0), []

    def visit(u):
        colour[u] = 1
        stack.append(u)
        for v in sorted(graph[u]):
            if colour[v] == 1:
                return stack[stack.index(v) :] + [v]
            if colour[v] == 0 and (found := visit(v)):
                return found
        colour[u] = 2
        stack.pop()
        return None

    for u in sorted(graph):
        if colour[u] == 0 and (found := visit(u)):
            return found
    return None


def test_the_cycle_finder_finds_a_cycle_and_accepts_a_dag():
    assert _cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert _cycle({"a": {"a"}}) == ["a", "a"]
    assert _cycle({"a": {"b", "c"}, "b": {"c"}, "c": set()}) is None


def test_the_cli_package_has_no_import_cycle():
    graph = cli_import_graph()
    assert {"app", "common", "staging", "derive", "fleet"} <= set(graph)
    assert _cycle(graph) is None


def test_the_cli_dependencies_point_one_way():
    graph = cli_import_graph()
    assert [m for m, deps in graph.items() if "app" in deps] == ["__init__"]  # only the package imports app
    assert graph["common"] == set()  # the shared helpers import no command module
    assert graph["staging"] <= {"common"}
    commands = {"derive", "profile", "fleet", "reproduce", "compare", "bench", "campaign", "schema"}
    assert commands <= graph["app"]
    shared = {"common", "staging", "guard", "claims", "scenario"}
    for m in shared:
        assert not graph[m] & (commands | {"app", "__init__"}), (m, graph[m])


# The stages of the pipeline, bottom to top: a module may import its own package and the packages below it,
# never one above. ``errors``, ``_validate`` and ``yamlio`` are the foundation every layer uses. The testing
# package is a front end beside the CLI: it may use the CLI's loaders (``cli.claims``, ``cli.guard``).
LAYERS = [
    {"errors", "_validate", "yamlio"},
    {"model"},
    {"controllers"},
    {"paths"},
    {"fleet"},
    {"verify"},
    {"analysis"},
    {"scenarios"},
    {"campaign"},
    {"falsify"},
    {"report"},
    {"bench"},
    {"cli", "__main__"},
    {"testing"},
]
RANK = {name: i for i, layer in enumerate(LAYERS) for name in layer}


def package_of(module):
    """The stage of a dotted toolkit module name (``toolkit.fleet.loop`` -> ``fleet``), or None for ``toolkit``."""
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else None


def toolkit_imports(path):
    """The toolkit modules a file imports (absolute names), at module level or inside a function."""
    out = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and node.level == 0 and node.module and node.module.startswith("toolkit"):
            if node.module == "toolkit":
                out |= {f"toolkit.{a.name}" for a in node.names}
            else:
                out.add(node.module)
        elif isinstance(node, ast.Import):
            out |= {a.name for a in node.names if a.name.startswith("toolkit")}
    return out


def test_every_stage_is_a_package_with_a_docstring():
    stages = {p.name for p in PKG.iterdir() if p.is_dir() and (p / "__init__.py").exists()}
    assert stages == set(RANK) - {"errors", "_validate", "yamlio", "__main__"}
    for name in stages:
        doc = ast.get_docstring(ast.parse((PKG / name / "__init__.py").read_text()))
        assert doc and len(doc.split()) >= 12, f"toolkit/{name}/__init__.py: no one-paragraph docstring"


def test_the_stages_import_downwards_only():
    offenders = []
    for p in modules():
        r = rel(p)
        if r == "__init__.py":
            continue  # the public API re-exports from every stage
        own = RANK[r.split("/")[0].removesuffix(".py")]
        for m in toolkit_imports(p):
            stage = package_of(m)
            if stage is None or stage not in RANK:
                # ``from toolkit import Name`` of a re-exported class: the top-level package sits above everything
                offenders.append(f"{r} imports {m}")
            elif RANK[stage] > own and not (
                r.startswith("testing/") and m in {"toolkit.cli.claims", "toolkit.cli.guard"}
            ):
                offenders.append(f"{r} imports {m}")
    assert offenders == []


def test_no_module_is_much_over_600_lines():
    long = [f"{rel(p)}: {n}" for p in modules() if (n := len(p.read_text().splitlines())) > 650]
    assert long == []
