"""Every public result type with a time series converts to a pandas DataFrame laid out as
softgrip.read_log's (docs/views.md): index `t` [s], units by column in attrs["units"] (`t`
included). The values are checked against a reading that is not softgrip's: the record's CSV
parsed by the csv module, the result's own arrays, the reference evaluated at the index's times.
A result type without a time series is named here with the reason, so a new result type that
has one and no frame fails the first test."""

from __future__ import annotations

import csv
import inspect

import numpy as np
import pytest

import softgrip
from softgrip.tip import control as cartesian
from softgrip.hands import grasp
from softgrip.finger import validation
from softgrip.cli import main
from softgrip.tip.reach import ProjectedReference, reachable_reference

from test_views import closed_loop, grasp_run, hand_run, parse_csv, tip_run

#: Result types that have a time series: each has .to_dataframe().
WITH_TIME_SERIES = {
    "softgrip.finger.control.ClosedLoopResult", "softgrip.tip.control.TipRunResult", "softgrip.hands.grasp.GraspResult",
    "softgrip.rig.log.RigLog", "softgrip.rig.record.Record", "softgrip.finger.simulate.Trajectory",
    "softgrip.finger.validation.ValidationResult", "softgrip.tip.reach.ProjectedReference",
}
#: Result types without one, and why (the sweep's table: softgrip.study.results_frame).
WITHOUT = {
    "softgrip.finger.identification.IdentificationResult": "parameters and their standard errors",
    "softgrip.finger.compliance.ComplianceResult": "steady-state samples of a fit, not a run",
    "softgrip.tip.inverse_kinematics.IKResult": "one pose",
    "softgrip.study.tune.TuneResult": "the tuning trials (trials.csv)",
}


def public_result_types():
    import importlib
    import pkgutil

    names = set()
    for info in pkgutil.walk_packages(softgrip.__path__, "softgrip."):
        if info.name == "softgrip.__main__" or info.name.startswith(("softgrip.tracking", "softgrip.experiments",
                                                                     "softgrip.commands")):
            continue
        mod = importlib.import_module(info.name)
        for nm, obj in vars(mod).items():
            if inspect.isclass(obj) and obj.__module__ == info.name and not nm.startswith("_") and \
                    (nm.endswith("Result") or nm in ("Trajectory", "RigLog", "Record", "ProjectedReference")):
                names.add(f"{info.name}.{nm}")
    return names


def test_every_result_type_with_a_time_series_has_a_frame():
    found = public_result_types()
    assert found == WITH_TIME_SERIES | set(WITHOUT), (
        f"new: {sorted(found - WITH_TIME_SERIES - set(WITHOUT))}; gone: {sorted(WITH_TIME_SERIES | set(WITHOUT) - found)}")
    import importlib

    for name in WITH_TIME_SERIES:
        mod, _, cls = name.rpartition(".")
        assert callable(getattr(getattr(importlib.import_module(mod), cls), "to_dataframe", None)), name


@pytest.mark.parametrize("make", [closed_loop, hand_run, tip_run, grasp_run])
def test_a_simulated_run_and_its_mcap_give_the_frame_of_its_csv(make, tmp_path):
    res = make()
    df = res.to_dataframe()  # a method of every simulated result, GraspResult included
    path = res.to_record().write(tmp_path / "r.csv")
    header, names, cols = parse_csv(path)
    assert df.index.name == "t" and list(df.columns) == names[1:]
    assert df.attrs["units"] == dict(zip(names, header["units"].split(",")))
    for nm in names:
        got = df.index.to_numpy() if nm == "t" else df[nm].to_numpy()
        assert got.tobytes() == cols[nm].tobytes(), nm
    back = softgrip.read_log(res.write_mcap(tmp_path / "r.mcap"))
    for nm in names[1:]:
        assert back[nm].to_numpy().tobytes() == cols[nm].tobytes(), nm


def test_an_open_loop_trajectory():
    f = softgrip.Finger.thesis()
    traj = softgrip.simulate(f, [0.1, 0.2], [0.0, 0.0], [1.0, 0.5], dt=2e-3, duration=0.2)
    df = traj.to_dataframe()
    assert df.index.name == "t" and list(df.columns) == ["q_1", "q_2", "dq_1", "dq_2"]
    np.testing.assert_array_equal(df.index.to_numpy(), np.arange(101) * 2e-3)
    t, q, dq = traj
    for i in range(2):
        assert df[f"q_{i + 1}"].to_numpy().tobytes() == q[:, i].tobytes()
        assert df[f"dq_{i + 1}"].to_numpy().tobytes() == dq[:, i].tobytes()
    assert df.attrs["units"] == {"t": "s", "q_1": "rad", "q_2": "rad", "dq_1": "rad/s", "dq_2": "rad/s"}
    # the rates are the angles' derivative (a check of the columns' pairing, not of the model)
    mid = np.gradient(df["q_2"].to_numpy(), df.index.to_numpy())[20:-1]
    np.testing.assert_allclose(mid, df["dq_2"].to_numpy()[20:-1], atol=0.05 * np.abs(df["dq_2"]).max())


def read_plain_csv(path):
    """{column: float array} of a record by the csv module, header lines skipped."""
    with open(path, newline="") as fh:
        rows = [r for r in csv.reader(fh) if r and not r[0].startswith("#")]
    data = np.array(rows[1:], dtype=float)
    return {nm: data[:, j] for j, nm in enumerate(rows[0])}


def test_a_validation_of_a_rig_log(tmp_path):
    path = tmp_path / "log.csv"
    assert main(["rig-sim", "--protocol", "validation", "--duration", "2", "--out", str(path)]) == 0
    cols = read_plain_csv(path)
    res = validation.validate(softgrip.RigLog.read_csv(path), softgrip.Finger.thesis(), skip=0.5)
    df = res.to_dataframe()
    assert list(df.columns) == ["p_1", "p_2", "q_1", "q_2", "q_sim_1", "q_sim_2"]
    assert df.index.to_numpy().tobytes() == cols["t"].tobytes()
    for nm in ("p_1", "p_2", "q_1", "q_2"):  # the log's measured values, as the CSV has them
        assert df[nm].to_numpy().tobytes() == cols[nm].tobytes(), nm
    assert df.attrs["units"] == {"t": "s", "p_1": "bar", "p_2": "bar", "q_1": "rad", "q_2": "rad",
                                 "q_sim_1": "rad", "q_sim_2": "rad"}
    late = df.index.to_numpy() - cols["t"][0] >= 0.5
    for i in (1, 2):  # the frame's columns give the result's RMSE again
        e = (df[f"q_sim_{i}"] - df[f"q_{i}"]).to_numpy()[late]
        assert np.sqrt(np.mean(e ** 2)) == pytest.approx(df.attrs["rmse"][i - 1], rel=1e-12)
    assert df.attrs["source"] == str(path)


def test_a_projected_reference():
    f = softgrip.Finger.thesis()
    ref = cartesian.thesis_path()
    proj = reachable_reference(f, ref, 4.0, 2.0, rate=10.0)
    assert isinstance(proj, ProjectedReference)
    df = proj.to_dataframe()
    t = df.index.to_numpy()
    np.testing.assert_array_equal(t, np.linspace(0.0, 4.0, 41))
    printed = np.array([ref.at(tt)[0] for tt in t])  # the printed path, evaluated here
    np.testing.assert_array_equal(df[["printed_x", "printed_y"]].to_numpy(), printed)
    out = df["projected"].to_numpy() == 1
    assert out.any() and not out.all()  # the thesis path leaves the 2 bar workspace in places
    np.testing.assert_array_equal(df[["reachable_x", "reachable_y"]].to_numpy()[~out], printed[~out])
    assert (df["distance"].to_numpy()[out] > 0).all() and (df["distance"].to_numpy()[~out] == 0).all()
    assert df.attrs["units"]["printed_x"] == "m" and df.attrs["units"]["projected"] == "1"


def test_a_grasp_result_without_a_record_says_so():
    res = grasp_run()
    res.record = None
    with pytest.raises(TypeError, match="GraspResult carries no record"):
        res.to_dataframe()
