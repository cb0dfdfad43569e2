"""The controllers' gains tables (control/controller_settings.hpp) from Python: every field of
every gains table is accepted by its controller's dict reader (and one just outside its bounds
refused naming the key), is a key the sweep takes, round-trips through the sweep's rig gains
file (TOML spelling and unit from the declaration), and is listed in the generated docs. The
tests walk the tables, so a field added to a C++ declaration is covered here with no edit."""

import math
import sys
from pathlib import Path

import pytest

import softgrip
from softgrip.tip import control as cartesian
from softgrip.finger import control
from softgrip.hands import shaped_locked as grasp_control
from softgrip.finger.control import CONTROLLER_NAMES
from softgrip.settings import controller_settings, tables
from softgrip.settings_docs import render
from softgrip.study.gains import RIG_GAIN_KEYS, load_gains, write_gains
from softgrip.study.grasp_spec import GRASP_CONTROLLERS
from softgrip.study.spec import CONTROLLER_KEYS, SpecError, parse_spec

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

FINGER = softgrip.Finger.thesis()
DICT = controller_settings("dict")
FILE = controller_settings("file")

#: Each gains table's Python controller (the constant controller has none: the rig's helper).
BUILD = {
    "pid": lambda g: control.PidController(FINGER, **g),
    "adaptive": lambda g: control.AdaptiveSlidingController(FINGER, preset="normalised", **g),
    "cartesian_adaptive": lambda g: cartesian.CartesianAdaptiveController(FINGER, **g),
    "cartesian_fl": lambda g: cartesian.CartesianFlController(FINGER, **g),
    "shaped_locked": lambda g: grasp_control.ShapedLockedController(FINGER, FINGER, **g),
}
FIELDS = [(name, f) for name, t in DICT.items() if name in BUILD for f in t.fields]


def _id(p):
    return f"{p[0]}.{p[1].name}"


def _gains(f, value) -> dict:
    """{name: value}, a dotted name (a nested table's field: "sequence.hold_time") nested."""
    *groups, key = f.name.split(".")
    out = {key: value}
    for g in reversed(groups):
        out = {g: out}
    return out


def _inside(f):
    """A value in bounds beside the default (the kind's shape)."""
    if f.kind == "bool":
        return not f.default
    if f.kind == "integer":
        return int(f.default) + 1 if f.contains(f.default + 1) else int(f.default) - 1
    base = f.default if f.kind == "number" else (f.default[0] if f.default else 1.0)
    for v in (base * 0.5, base + 0.5, base * 2.0, 0.5 * (f.lo + f.hi) if math.isfinite(f.lo + f.hi) else 1.0):
        if f.contains(v) and v != base:
            return v if f.kind == "number" else [v] * (len(f.default) if f.kind == "vec2" else 1)
    return f.default


def test_every_registry_entry_names_a_gains_table_and_its_fingers():
    assert {c["gains"] for c in CONTROLLER_NAMES} == set(DICT)
    by_name = {c["name"]: c["fingers"] for c in CONTROLLER_NAMES}
    assert by_name == {"pid": 0, "adaptive_sliding": 0, "constant": 0, "cartesian_adaptive": 1,
                       "cartesian_fl": 1, "shaped-locked": 2}


@pytest.mark.parametrize("name,f", FIELDS, ids=[_id(p) for p in FIELDS])
def test_every_gain_is_accepted_by_its_controllers_dict_reader(name, f):
    if f.name in ("theta_min", "theta_max"):  # 3n bounds that must contain the start
        value = [0.0] * 6 if f.name == "theta_min" else [1e3] * 6
    elif f.name in ("Ld",) and name == "cartesian_adaptive":
        value = [0.02]
    elif f.default is None:  # "never" (None): any finite value in bounds
        value = max(f.lo, 0.0) + 1.0
    else:
        value = _inside(f)
    gains = _gains(f, value)
    if f.name in ("sequence.enabled", "slip.enabled"):  # both act on the grip-force law's squeeze
        gains["regulate_squeeze"] = True
    BUILD[name](gains)


@pytest.mark.parametrize("name,f", [p for p in FIELDS if p[1].kind == "number" and math.isfinite(p[1].lo)],
                         ids=[_id(p) for p in FIELDS if p[1].kind == "number" and math.isfinite(p[1].lo)])
def test_a_gain_just_below_its_bound_is_refused_naming_the_key(name, f):
    bad = f.lo if f.lo_open else math.nextafter(f.lo, -math.inf)
    with pytest.raises(ValueError, match=rf"\b{f.name} = "):
        BUILD[name](_gains(f, bad))


def test_unknown_gains_are_refused_listing_the_table():
    with pytest.raises(KeyError, match="unknown key 'kq'; expected one of: kp, ki, kd"):
        control.PidController(FINGER, kq=1.0)


@pytest.mark.parametrize("name", ["pid", "adaptive"])
def test_every_finger_gain_is_a_sweep_key_and_the_rigs_but_what_the_rig_sets(name):
    assert set(DICT[name].names()) <= set(CONTROLLER_KEYS[name])
    rig = {f.name for f in DICT[name].fields if not f.host_sets}
    assert rig <= set(RIG_GAIN_KEYS[name])
    assert not {"p_max", "rate_limit"} & set(RIG_GAIN_KEYS[name])


def test_every_shaped_locked_gain_is_a_grasp_sweep_key():
    assert set(DICT["shaped_locked"].names()) <= set(GRASP_CONTROLLERS["shaped-locked"])


@pytest.mark.parametrize("name", ["pid", "adaptive"])
def test_the_rig_gains_file_writes_the_rigs_spelling_and_reads_back(name, tmp_path):
    gains = {f.name: _inside(f) for f in DICT[name].fields
             if not f.host_sets and f.kind in ("number", "vector") and f.default not in ([], None)}
    path = write_gains(tmp_path / "g.toml", name, gains)
    doc = tomllib.loads(path.read_text())["controller"][name]
    for f, w in zip(DICT[name].fields, FILE[name].fields):  # an independent reading: tomllib
        if f.name in gains:
            got = doc[w.name]
            want = gains[f.name]
            scale = f.file_scale
            if isinstance(want, list):
                assert [x * scale for x in got] == pytest.approx(want, rel=1e-12), f.name
            else:
                assert got * scale == pytest.approx(want, rel=1e-12), f.name
    back_name, back = load_gains(path)
    assert back_name == name
    assert back.keys() == gains.keys()
    for k, v in gains.items():
        assert back[k] == pytest.approx(v, rel=1e-12), k


def test_a_sweep_refuses_a_controller_that_does_not_drive_its_fingers():
    # the registry says shaped-locked drives K = 2; a finger study of K = 3 has none of it
    with pytest.raises(SpecError, match="drives K = 2, not K = 3"):
        from softgrip.study import finger_spec, spec_tables

        c = spec_tables._Checker("x.toml", "")
        finger_spec._require_fingers(c, "shaped-locked", 3)


def test_every_gain_the_rig_reads_is_in_the_generated_docs():
    t = tables()
    for name, table in FILE.items():
        key = "gripper.shaped_locked" if name == "shaped_locked" else f"controller.{name}"
        assert t[key] is not None
        text = render(table)
        for f in table.fields:
            if f.host_sets:
                assert f"| `{f.name}` |" not in text, f.name
            else:
                assert f"| `{f.name}` |" in text, f.name
        page = Path(__file__).resolve().parents[2] / "docs" / "rig.md"
        assert text in page.read_text(), f"{key}: run scripts/gen_settings_docs.py"
