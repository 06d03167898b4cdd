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
PLOTTING = {"report/plotting.py", "report/animation.py", "report/campaign_figures.py"}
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
# package is a front end beside the CLI: it may use the CLI's loaders (``cli.claims``, ``cli.guard``). ``startup``
# (the Ctrl-C held during the toolkit's import) is below everything: it imports nothing of the toolkit; ``faces``
# (the lazy package faces) imports only ``startup``.
LAYERS = [
    {"errors", "_validate", "yamlio", "startup", "faces"},
    {"model"},
    {"controllers"},
    {"paths"},
    {"fleet"},
    {"verify"},
    {"analysis"},
    {"scenarios"},
    {"campaign"},
    {"falsification"},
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


def lazy_face_modules(tree) -> dict:
    """``{name: module}`` of a lazy package face: the table of its ``lazy_exports(__name__, {...})`` (toolkit.faces).

    A lazy face imports each module on first use of one of its names; the table is its import list all the same.
    """
    out = {}
    for node in ast.walk(tree):
        if (
            isinstance(node, ast.Call)
            and getattr(node.func, "id", None) == "lazy_exports"
            and len(node.args) == 2
            and isinstance(node.args[1], ast.Dict)
        ):
            out |= {ast.literal_eval(k): ast.literal_eval(v) for k, v in zip(node.args[1].keys, node.args[1].values)}
    return out


def toolkit_imports(path):
    """The toolkit modules a file imports (absolute names), at module level or inside a function (or lazily)."""
    tree = ast.parse(path.read_text())
    out = {m for m in lazy_face_modules(tree).values() if m.startswith("toolkit")}
    for node in ast.walk(tree):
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
    assert stages == set(RANK) - {"errors", "_validate", "yamlio", "startup", "faces", "__main__"}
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


# ---------------------------------------------------------------- the import graph of toolkit/ and derivations/
ROOT = PKG.parent
TOPS = ("toolkit", "derivations")


def _module_files():
    """``{dotted module name: file}`` of every module of ``toolkit`` and ``derivations`` (a package by its name)."""
    out = {}
    for top in TOPS:
        for p in (ROOT / top).rglob("*.py"):
            parts = list(p.relative_to(ROOT).with_suffix("").parts)
            if parts[-1] == "__init__":
                parts = parts[:-1]
            out[".".join(parts)] = p
    return out


def import_graph():
    """``{module: set of modules it imports}`` over toolkit/ and derivations/, from their ASTs.

    Every import counts, at module level or inside a function, absolute or relative: a lazy import is still a
    dependency, and hiding a circle in a function does not remove it. ``from pkg import name`` is an edge to the
    submodule ``pkg.name`` when there is one, else to the package's ``__init__`` (its face).
    """
    files = _module_files()
    graph = {}
    for mod, p in files.items():
        is_pkg = p.name == "__init__.py"
        tree = ast.parse(p.read_text())
        deps = set(lazy_face_modules(tree).values())  # a lazy face's table: an import on first use
        for node in ast.walk(tree):
            if isinstance(node, ast.Import):
                deps |= {a.name for a in node.names if a.name.split(".")[0] in TOPS}
            elif isinstance(node, ast.ImportFrom):
                if node.level:
                    base = mod.split(".") if is_pkg else mod.split(".")[:-1]
                    base = base[: len(base) - (node.level - 1)]
                    target = ".".join(base + ([node.module] if node.module else []))
                else:
                    target = node.module
                if not target or target.split(".")[0] not in TOPS:
                    continue
                for a in node.names:
                    sub = f"{target}.{a.name}"
                    deps.add(sub if sub in files else target)
        graph[mod] = {d for d in deps if d in files and d != mod}
    return graph


def _strongly_connected(graph):
    """The strongly connected components with more than one module (Tarjan), each sorted: the import circles."""
    index, low, stack, on, out = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def test_the_component_finder_finds_circles_and_accepts_a_dag():
    assert _strongly_connected({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]
    assert _strongly_connected({"a": {"b", "c"}, "b": {"c"}, "c": set()}) == []


def test_no_import_circle_in_toolkit_or_derivations():
    graph = import_graph()
    assert {"toolkit.fleet", "derivations", "toolkit.cli.app"} <= set(graph)
    assert _strongly_connected(graph) == []


def test_no_module_imports_the_face_of_its_own_package():
    """A module imports the module that defines a name, never an ancestor package's ``__init__``: the face
    re-exports the package, so importing it from inside would be a climb back up (and a circle)."""
    climbs = [f"{m} -> {d}" for m, deps in import_graph().items() for d in deps if m.startswith(d + ".")]
    assert climbs == []


def test_no_module_over_600_lines():
    long = [
        f"{p.relative_to(ROOT)}: {n}" for p in _module_files().values() if (n := len(p.read_text().splitlines())) > 600
    ]
    assert long == []


def test_the_fleet_package_has_at_most_12_modules_at_its_top_level():
    top = sorted(p.name for p in (PKG / "fleet").glob("*.py"))
    assert len(top) <= 12, top


def test_the_derivations_face_is_short():
    init = ROOT / "derivations" / "__init__.py"
    assert len(init.read_text().splitlines()) < 60


def _assigns(node, name) -> bool:
    return isinstance(node, ast.Assign) and [ast.unparse(t) for t in node.targets] == [name]


def _faces():
    return [p for p in _module_files().values() if p.name == "__init__.py" and p.parent.name != "cli"]


def test_every_package_init_is_a_face():
    """``__init__.py``: a docstring, ``__all__``, imports; no function, class or other statement (no logic).

    The forms allowed besides: ``with sigint_deferred():`` holding imports only (toolkit.startup), and a lazy
    face's ``__getattr__, __dir__ = lazy_exports(__name__, {name: module})`` (toolkit.faces), whose table names
    every ``__all__`` entry not imported above it.
    """
    offenders = []
    for p in _faces():
        tree = ast.parse(p.read_text())
        names = set()
        for node in tree.body[1:] if ast.get_docstring(tree) else tree.body:
            if isinstance(node, ast.Import | ast.ImportFrom):
                continue
            if (
                isinstance(node, ast.With)
                and [ast.unparse(i.context_expr) for i in node.items] == ["sigint_deferred()"]
                and all(isinstance(b, ast.Import | ast.ImportFrom) for b in node.body)
            ):
                continue
            if (
                isinstance(node, ast.Assign)
                and ast.unparse(node.targets[0]) == "(__getattr__, __dir__)"
                and getattr(node.value.func, "id", None) == "lazy_exports"
            ):
                imported = {
                    a.asname or a.name for n in tree.body if isinstance(n, ast.ImportFrom) for a in n.names
                } | set(lazy_face_modules(tree))
                if set(ast.literal_eval(next(a for a in tree.body if _assigns(a, "__all__")).value)) - imported:
                    offenders.append(f"{p.relative_to(ROOT)}: a name of __all__ neither imported nor lazy")
                continue
            if isinstance(node, ast.Assign) and len(node.targets) == 1 and isinstance(node.targets[0], ast.Name):
                names.add(node.targets[0].id)
                if node.targets[0].id in {"__all__", "__version__"}:
                    continue
            offenders.append(f"{p.relative_to(ROOT)}:{node.lineno}")
        if "__all__" not in names:
            offenders.append(f"{p.relative_to(ROOT)}: no __all__")
    assert offenders == []


# ---------------------------------------------------------------- numpydoc of every public name of every package
def _section(doc: str, *names) -> bool:
    lines = doc.splitlines()
    return any(
        lines[i].strip() in names and set(lines[i + 1].strip()) == {"-"} and len(lines[i + 1].strip()) >= 3
        for i in range(len(lines) - 1)
    )


def _signature_params(obj):
    try:
        sig = inspect.signature(obj)
    except (TypeError, ValueError):
        return []
    return [p for n, p in sig.parameters.items() if n not in {"self", "cls"}]


def numpydoc_defects(obj, name: str) -> list:
    """What a public function or class lacks of a numpydoc docstring: the docstring itself, a Parameters
    section when it takes arguments, a Returns (or Yields) section when a function returns something."""
    import enum
    import typing

    doc = inspect.getdoc(obj) or ""
    if not doc:
        return [f"{name}: no docstring"]
    out = []
    if inspect.isclass(obj):
        if issubclass(obj, enum.Enum) or getattr(obj, "_is_protocol", False) or issubclass(obj, BaseException):
            return out
        init = obj.__dict__.get("__init__") or (obj.__init__ if "__dataclass_fields__" in obj.__dict__ else None)
        if init is not None and _signature_params(obj) and not _section(doc, "Parameters", "Attributes"):
            out.append(f"{name}: no Parameters or Attributes section")
        return out
    if not callable(obj) or isinstance(obj, typing.TypeVar):
        return out
    if _signature_params(obj) and not _section(doc, "Parameters"):
        out.append(f"{name}: no Parameters section")
    ret = inspect.signature(obj).return_annotation if _signature_params(obj) is not None else None
    returns_none = ret in (None, "None") or ret is type(None)
    if not returns_none and not _section(doc, "Returns", "Yields"):
        out.append(f"{name}: no Returns section")
    return out


def _public_callables():
    import importlib

    for p in _faces():
        mod_name = ".".join(p.parent.relative_to(ROOT).parts)
        mod = importlib.import_module(mod_name)
        for n in getattr(mod, "__all__", ()):
            obj = getattr(mod, n)
            if (inspect.isclass(obj) or inspect.isfunction(obj)) and obj.__module__.split(".")[0] in TOPS:
                yield f"{mod_name}.{n}", obj


def test_the_numpydoc_checker_sees_missing_sections():
    def documented(x: float) -> float:
        """Twice x.

        Parameters
        ----------
        x : float
            A length (m).

        Returns
        -------
        float
            2 x (m).
        """
        return 2 * x

    def bare(x):
        """Twice x."""
        return 2 * x

    assert numpydoc_defects(documented, "documented") == []
    assert numpydoc_defects(bare, "bare") == ["bare: no Parameters section", "bare: no Returns section"]


def test_every_public_name_of_every_package_has_a_numpydoc_docstring():
    defects = [d for name, obj in _public_callables() for d in numpydoc_defects(obj, name)]
    assert defects == []
