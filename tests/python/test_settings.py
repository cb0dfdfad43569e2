"""The settings table (core/settings.hpp) from Python: every field of every exported table is
accepted by the dict reader, checked against its bounds there and by the sweep, and listed in
the generated docs. The tests walk the table, so a field added to a C++ declaration is covered
here with no edit: if a reader or the docs missed it, a case below fails for that key."""

import math
import re

import pytest
from hypothesis import HealthCheck, given, settings as hsettings, strategies as st

import softgrip
from softgrip import _core
from softgrip.settings import rig_settings
from softgrip.settings_docs import PAGES, generate, render
from softgrip.study.spec import SpecError, parse_spec

from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
RIG = rig_settings()
FINGER = softgrip.Finger.thesis()
NUMERIC = [f for f in RIG.fields if f.kind in ("number", "integer")]
#: plausible magnitudes for unbounded ends (a sample rate of 1e300 Hz is in bounds but useless to run)
SPAN = 1e3


def _nest(name: str, value, enable=False) -> dict:
    """{"camera": {"rate": v, "enabled": False}} for "camera.rate": the group left switched
    off, so that only the reader's bounds apply, not validate()'s rules between keys."""
    group, _, leaf = name.rpartition(".")
    if not group:
        return {name: value}
    inner = {leaf: value}
    if leaf != "enabled":
        inner.setdefault("enabled", enable)
    return {group: inner}


def _read_back(config: dict, name: str):
    out = _core.VirtualRig(FINGER, config).config
    for part in name.split("."):
        out = out[part]
    return out


def _in_bounds(f):
    lo = f.lo if math.isfinite(f.lo) else -SPAN
    hi = f.hi if math.isfinite(f.hi) else SPAN
    if f.kind == "integer":
        lo = math.floor(lo) + (1 if f.lo_open and lo == math.floor(lo) else 0)
        return st.integers(int(math.ceil(lo)), int(min(hi, 64)))
    return st.floats(lo, hi, exclude_min=f.lo_open, exclude_max=f.hi_open, allow_nan=False)


def _just_outside(f) -> list:
    out = [math.nan] if f.kind == "number" else []
    if math.isfinite(f.lo):
        out.append(f.lo if f.lo_open else (f.lo - 1 if f.kind == "integer" else math.nextafter(f.lo, -math.inf)))
    if math.isfinite(f.hi):
        out.append(f.hi if f.hi_open else (f.hi + 1 if f.kind == "integer" else math.nextafter(f.hi, math.inf)))
    return out


def test_every_default_is_within_its_bounds():
    for f in RIG.fields:
        if f.kind in ("number", "integer", "unsigned"):
            assert f.contains(f.default), f.name
        if f.kind in ("vec2", "vector"):
            assert all(f.contains(x) for x in f.default), f.name
        if f.kind == "choice":
            assert f.default in f.choices, f.name


def test_the_table_is_the_dict_readers_keys():
    # the dict writer writes exactly the table's keys (groups as sub-dicts), the reader takes them back
    d = _core.default_rig_config()
    flat = {f"{k}.{kk}" if isinstance(v, dict) else k for k, v in d.items() for kk in (v if isinstance(v, dict) else [None])}
    assert flat == set(RIG.names())
    assert _core.VirtualRig(FINGER, d).config == d


@pytest.mark.parametrize("f", NUMERIC, ids=lambda f: f.name)
@hsettings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(data=st.data())
def test_a_value_in_bounds_is_read_and_written_back(f, data):
    v = data.draw(_in_bounds(f))
    assert _read_back(_nest(f.name, v), f.name) == v


@pytest.mark.parametrize("f", NUMERIC, ids=lambda f: f.name)
def test_a_value_just_outside_its_bounds_is_refused_by_the_dict_reader_and_the_sweep(f):
    for bad in _just_outside(f):
        with pytest.raises(ValueError, match=rf"{f.name}( = |: )"):
            _core.VirtualRig(FINGER, _nest(f.name, bad))
        if math.isnan(bad):
            continue  # TOML has nan, but a spec's constant nan is the rig's to refuse
        with pytest.raises(SpecError, match=rf"^s\.toml:\d+: rig\.{re.escape(f.name)}: .*must be {re.escape(f.requirement)}"):
            parse_spec(f"[rig]\n{f.name} = {bad!r}\n", "s.toml")


@pytest.mark.parametrize("f", [f for f in RIG.fields if f.name != "seed"], ids=lambda f: f.name)
def test_every_key_but_the_seed_is_a_sweep_rig_key(f):
    value = f.default if f.default is not None else 1.0
    text = repr(value).replace("True", "true").replace("False", "false").replace("'", '"')
    study = parse_spec(f"[rig]\n{f.name} = {text}\n", "s.toml")
    assert [(p.group, p.key) for p in study.parameters] == [("rig", f.name)]
    assert study.parameters[0].per_segment == f.per_segment


def test_the_seed_is_not_a_sweep_key():
    with pytest.raises(SpecError, match="rig.seed: unknown key"):
        parse_spec("[rig]\nseed = 3\n", "s.toml")


def test_unknown_keys_are_refused_listing_the_known_ones():
    with pytest.raises(KeyError, match="'camera': unknown key 'rat'; expected one of: enabled, rate, latency"):
        _core.VirtualRig(FINGER, {"camera": {"rat": 30.0}})


def test_every_key_is_in_the_generated_docs_and_the_committed_docs_are_the_generated():
    table = render(RIG)
    for f in RIG.fields:
        assert f"| `{f.name}` |" in table, f.name
    for path, text in generate(ROOT).items():
        assert path.read_text() == text, f"{path.relative_to(ROOT)}: run scripts/gen_settings_docs.py"
    assert set(PAGES) >= {"virtual_rig"}


# ---- the gripper's table: object, contact, frame (finger1/finger2 are the rig's, above) ------

from softgrip.settings import gripper_settings  # noqa: E402

GRIPPER = gripper_settings()
GRIPPER_OWN = [f for f in GRIPPER.fields if not f.name.startswith(("finger1.", "finger2."))]
GRIPPER_NUMERIC = [f for f in GRIPPER_OWN if f.kind == "number"]
GRASP_SPEC = '[study]\nkind = "grasp"\n'


def _gripper_config(name: str, value) -> dict:
    group, _, leaf = name.rpartition(".")
    return {group: {leaf: value}} if group else {name: value}


def test_the_gripper_table_is_its_dict_readers_keys_with_the_rigs_per_finger():
    d = _core.GripperRig(FINGER, FINGER, None).config
    assert set(d["finger1"]) == set(d["finger2"]) == set(_core.default_rig_config())
    own = {f"{k}.{kk}" if isinstance(v, dict) else k for k, v in d.items() if k not in ("finger1", "finger2")
           for kk in (v if isinstance(v, dict) else [None])}
    assert own == {f.name for f in GRIPPER_OWN}
    assert {f"finger1.{n}" for n in RIG.names()} <= set(GRIPPER.names())
    assert _core.GripperRig(FINGER, FINGER, d).config == d


@pytest.mark.parametrize("f", GRIPPER_NUMERIC, ids=lambda f: f.name)
@hsettings(max_examples=10, deadline=None)
@given(data=st.data())
def test_a_gripper_value_in_bounds_is_read_back(f, data):
    v = data.draw(_in_bounds(f).filter(lambda x: x != 0.0 or f.name != "object.inertia"))  # 0: "in use" is written
    out = _core.GripperRig(FINGER, FINGER, _gripper_config(f.name, v)).config
    for part in f.name.split("."):
        out = out[part]
    assert out == v


@pytest.mark.parametrize("f", GRIPPER_NUMERIC, ids=lambda f: f.name)
def test_a_gripper_value_just_outside_is_refused_by_the_dict_reader_and_the_grasp_sweep(f):
    for bad in _just_outside(f):
        with pytest.raises(ValueError, match=rf"{re.escape(f.name)}( = |: )"):
            _core.GripperRig(FINGER, FINGER, _gripper_config(f.name, bad))
        group, _, leaf = f.name.rpartition(".")
        if math.isnan(bad) or group not in ("object", "contact"):
            continue  # base_separation is not a grasp-sweep key
        with pytest.raises(SpecError, match=rf"^g\.toml:\d+: {re.escape(f.name)}: .*must be {re.escape(f.requirement)}"):
            parse_spec(f"{GRASP_SPEC}[{group}]\n{leaf} = {bad!r}\n", "g.toml")


@pytest.mark.parametrize("f", [f for f in GRIPPER_OWN if f.name.startswith(("object.", "contact."))], ids=lambda f: f.name)
def test_every_object_and_contact_key_is_a_grasp_sweep_key(f):
    group, _, leaf = f.name.rpartition(".")
    value = 1.0 if f.default is None else f.default  # "never" (None) is left out of TOML: a time
    study = parse_spec(f"{GRASP_SPEC}[{group}]\n{leaf} = {value!r}\n", "g.toml")
    assert [(p.group, p.key) for p in study.parameters] == [(group, leaf)]


def test_the_gripper_docs_list_its_keys_and_the_fingers_as_one_row_each():
    table = render(GRIPPER)
    for f in GRIPPER_OWN:
        assert f"| `{f.name}` |" in table, f.name
    assert "| `finger1` | table |" in table and "finger1.sample_rate" not in table
