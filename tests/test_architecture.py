"""The architecture's rules, as tests: who imports what, who prints, what is documented."""

import ast
import inspect
import pathlib

import toolkit

PKG = pathlib.Path(toolkit.__file__).parent
CLI = {"cli.py", "cli_fleet.py", "__main__.py"}
# Front ends like the CLI: the assertion API and the pytest plugin run the derivations too (they do not print).
FRONT_ENDS = {"testing.py", "pytest_plugin.py"}


def modules():
    return [p for p in PKG.rglob("*.py")]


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
    offenders = [p.name for p in modules() if "derivations" in imported_names(p) and p.name not in CLI | FRONT_ENDS]
    assert offenders == []


def test_matplotlib_only_in_the_plotting_module_and_the_cli():
    offenders = [p.name for p in modules() if "matplotlib" in imported_names(p) and p.name not in CLI | {"plotting.py"}]
    assert offenders == []


def test_only_the_cli_prints():
    offenders = []
    for p in modules():
        if p.name in CLI:
            continue
        for node in ast.walk(ast.parse(p.read_text())):
            if isinstance(node, ast.Call) and getattr(node.func, "id", None) == "print":
                offenders.append(f"{p.name}:{node.lineno}")
    assert offenders == []


def test_every_public_name_is_exported_and_documented():
    for name in toolkit.__all__:
        obj = getattr(toolkit, name)
        if inspect.isclass(obj) or inspect.isfunction(obj):
            assert inspect.getdoc(obj), f"toolkit.{name} has no docstring"


def test_every_module_has_a_docstring():
    for p in modules():
        assert ast.get_docstring(ast.parse(p.read_text())), f"{p} has no module docstring"
