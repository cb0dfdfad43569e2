"""The layering written down is the real one: each C++ layer includes only the layers below it
(docs/architecture.md). Read from the sources' own #include lines, so a new include that
crosses a layer upwards fails here, and a change of the documented table must come with a
change of LAYERS below (the test also checks the table names the same dependencies)."""
from __future__ import annotations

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
