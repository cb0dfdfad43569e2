"""The layering written down is the real one: each C++ layer includes only the layers below it
(docs/architecture.md). Read from the sources' own #include lines, so a new include that
crosses a layer upwards fails here, and a change of the documented table must come with a
change of LAYERS below (the test also checks the table names the same dependencies).

The Python package (python/softgrip, by domain: docs/architecture.md) has rules of its own,
read from the sources with ast: no import cycle between its modules (lazy imports count),
cli.py only the table of subcommands, no function over 80 lines (bench/*.py too), and every
old module path of softgrip.old_paths still importing, with a warning naming the new one."""
from __future__ import annotations

import ast
import re
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
INCLUDE = REPO / "cpp" / "include" / "softgrip"
SOURCE = REPO / "cpp" / "src"

#: layer -> the layers it may include (besides itself), bottom up. io (the wire protocol and
#: the transports) needs nothing but the standard library and POSIX; rt (the real-time loop)
#: sits on io: RigLoop drives an io::Transport, and io never includes rt.
LAYERS = {
    "core": set(),
    "model": {"core"},
    "plant": {"core", "model"},
    "control": {"core", "model"},
    "io": set(),
    "rt": {"core", "model", "control", "io"},
}
INCLUDE_RE = re.compile(r'#include\s+"softgrip/([a-z_]+)(?:/[^"]*|\.hpp)"')


def layer_of(path: Path) -> str:
    for base in (INCLUDE, SOURCE):
        if base in path.parents:
            rel = path.relative_to(base)
            return rel.parts[0] if len(rel.parts) > 1 else rel.stem  # softgrip/model.hpp -> model
    raise AssertionError(path)


def includes():
    for base in (INCLUDE, SOURCE):
        for path in sorted(base.rglob("*")):
            if path.suffix in (".hpp", ".hxx", ".cpp"):
                for line_no, line in enumerate(path.read_text().splitlines(), 1):
                    m = INCLUDE_RE.search(line)
                    if m:
                        yield path, line_no, layer_of(path), m.group(1)


def test_every_include_goes_to_the_same_layer_or_one_below():
    wrong = [f"{p.relative_to(REPO)}:{n}: {frm} includes {to}"
             for p, n, frm, to in includes() if to != frm and to not in LAYERS[frm]]
    assert not wrong, "\n".join(wrong)


def test_every_layer_folder_is_known():
    folders = {p.name for p in INCLUDE.iterdir() if p.is_dir()} | {p.name for p in SOURCE.iterdir() if p.is_dir()}
    assert folders <= set(LAYERS), folders - set(LAYERS)


LAYER_CALL_RE = re.compile(r"softgrip_layer\(\s*([a-z_]+)(.*?)\)", re.S)


def cmake_layers():
    """layer -> the softgrip_<layer> libraries its target links, from cpp/src/<layer>/CMakeLists.txt."""
    out = {}
    for path in sorted(SOURCE.glob("*/CMakeLists.txt")):
        for name, rest in LAYER_CALL_RE.findall(path.read_text()):
            out[name] = set(re.findall(r"\bsoftgrip_([a-z_]+)", rest.split("DEPS", 1)[1])) if "DEPS" in rest else set()
    return out


def test_every_layer_folder_is_its_own_cmake_target_linking_only_layers_below():
    targets = cmake_layers()
    for folder in sorted(p.name for p in SOURCE.iterdir() if p.is_dir()):
        assert folder in targets, f"cpp/src/{folder}/ has no softgrip_layer({folder} ...) target"
    for layer, deps in targets.items():
        assert deps <= LAYERS[layer], f"softgrip_{layer} links {sorted(deps - LAYERS[layer])}, above or beside it"


def test_the_architecture_table_names_the_same_dependencies():
    text = (REPO / "docs" / "architecture.md").read_text()
    for layer, below in LAYERS.items():
        row = next((line for line in text.splitlines() if line.startswith(f"| {layer} ")), None)
        assert row is not None, f"docs/architecture.md has no row for the {layer} layer"
        depends = row.rstrip("|").split("|")[-1]
        named = set(re.findall(r"\b(core|model|plant|control|io|rt)\b", depends))
        assert named == below, f"{layer}: the table says {sorted(named)}, the code allows {sorted(below)}"


# ---- the Python package ------------------------------------------------------------------------

PACKAGE = REPO / "python" / "softgrip"
MAX_FUNCTION_LINES = 80


def module_name(path: Path) -> str:
    parts = list(path.relative_to(PACKAGE.parent).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _is_type_checking(node: ast.If) -> bool:
    test = node.test
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING")


def _imports(tree: ast.AST):
    """Every import statement, at module level or inside a function (a lazy import is still a
    dependency), except those under ``if TYPE_CHECKING:`` (never run)."""
    for node in ast.iter_child_nodes(tree):
        if isinstance(node, ast.If) and _is_type_checking(node):
            yield from (n for child in node.orelse for n in _imports(ast.Module(body=[child])))
            continue
        if isinstance(node, (ast.Import, ast.ImportFrom)):
            yield node
        yield from _imports(node)


def python_imports() -> dict[str, set[str]]:
    """module -> the softgrip modules it imports; ``from pkg import name`` counts as pkg.name when
    that is a module, else as pkg."""
    paths = {module_name(p): p for p in sorted(PACKAGE.rglob("*.py"))}
    modules = set(paths) | {"softgrip._core"}
    graph = {}
    for name, path in paths.items():
        package = name.split(".") if path.name == "__init__.py" else name.split(".")[:-1]
        deps = set()
        for node in _imports(ast.parse(path.read_text(), str(path))):
            if isinstance(node, ast.Import):
                deps |= {a.name for a in node.names if a.name.startswith("softgrip")}
                continue
            base = node.module or ""
            if node.level:
                base = ".".join(package[:len(package) - node.level + 1] + ([node.module] if node.module else []))
            if base.split(".")[0] != "softgrip":
                continue
            deps |= {f"{base}.{a.name}" if f"{base}.{a.name}" in modules else base for a in node.names}
        graph[name] = {d for d in deps if d != name and d != "softgrip._core"}
    return graph


def import_cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan), each a cycle."""
    index, low, stack, on_stack, cycles = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                cycles.append(sorted(component))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return cycles


def test_the_cycle_finder_finds_a_cycle():
    graph = {"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}
    assert import_cycles(graph) == [["a", "b", "c"]]
    assert import_cycles({"a": {"b"}, "b": set()}) == []


def test_the_import_graph_sees_lazy_and_relative_imports():
    graph = python_imports()
    assert "softgrip.rig.record" in graph["softgrip.rig.dataframe"]  # from .record import Record
    assert "softgrip.finger.control" in graph["softgrip.study.finger_run"]  # from ..finger import control
    assert "softgrip.hands.hand" in graph["softgrip.study.finger_run"]  # inside _simulate_hand


def test_no_import_cycle_inside_softgrip():
    cycles = import_cycles(python_imports())
    assert not cycles, "import cycles (each module imports the next, lazily or not):\n" + "\n".join(
        " <-> ".join(c) for c in cycles)


def test_cli_is_only_the_registry_of_subcommands():
    """cli.py maps subcommand names to modules and runs the parser; every subcommand's parser
    and body is in its module under softgrip/commands/."""
    tree = ast.parse((PACKAGE / "cli.py").read_text())
    functions = {n.name for n in ast.walk(tree) if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef))}
    assert functions <= {"build_parser", "main"}, f"cli.py defines {sorted(functions - {'build_parser', 'main'})}"
    calls = {n.func.attr for n in ast.walk(tree) if isinstance(n, ast.Call) and isinstance(n.func, ast.Attribute)}
    assert not calls & {"add_parser", "set_defaults"}, "cli.py builds a subcommand's parser"
    from softgrip import cli

    assert all(m.startswith("softgrip.commands.") for m in cli.COMMANDS.values())
    parser = cli.build_parser()
    sub = next(a for a in parser._actions if a.dest == "command")
    assert list(sub.choices) == list(cli.COMMANDS), "the table and the parser name different subcommands"


def long_functions():
    files = sorted(PACKAGE.rglob("*.py")) + sorted((REPO / "bench").glob("*.py"))
    for path in files:
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                lines = node.end_lineno - node.lineno + 1
                if lines > MAX_FUNCTION_LINES:
                    yield f"{path.relative_to(REPO)}:{node.lineno}: {node.name} has {lines} lines"


def test_no_python_function_is_longer_than_80_lines():
    long = list(long_functions())
    assert not long, "\n".join(long)


def test_every_old_module_path_imports_the_new_module_and_warns_naming_it():
    import importlib
    import sys
    import warnings

    from softgrip.old_paths import MOVED

    for old, new in MOVED.items():
        sys.modules.pop(f"softgrip.{old}", None)  # so the old path is looked up again
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            module = importlib.import_module(f"softgrip.{old}")
        assert module is importlib.import_module(f"softgrip.{new}"), old
        assert module.__name__ == module.__spec__.name == f"softgrip.{new}", old
        said = [str(w.message) for w in caught if issubclass(w.category, DeprecationWarning)]
        assert any(f"softgrip.{new}" in s and f"softgrip.{old}" in s for s in said), (old, said)


def test_an_old_path_serves_from_imports_and_the_package_names_stay():
    import warnings

    import softgrip

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        from softgrip.plotting_grasp import plot_systems
        from softgrip.sweep.spec import parse_spec
    from softgrip.plot.grasp import plot_systems as new_plot
    from softgrip.study.spec import parse_spec as new_parse

    assert plot_systems is new_plot and parse_spec is new_parse
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        import softgrip.simulate  # noqa: F401  the old module path: the package keeps its function
    assert callable(softgrip.simulate) and softgrip.simulate.__module__ == "softgrip.finger.simulate"
    for name in softgrip.__all__:
        assert getattr(softgrip, name) is not None, name
