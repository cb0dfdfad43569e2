"""Chapter 4 (thesis "Dynamic Model" / "Identification"): identify the finger on the virtual
rig with the thesis ramp and with our multisine, validate with the thesis sine input, and
set the numbers beside Tables 3.2 and 3.4.

The default virtual rig's true finger is the thesis finger (Table 3.2), so the identified
values can be checked against the truth; its unmodelled effects are sensor noise,
quantisation, the 30 Hz filter and the pneumatic lag (not the real rig's material
nonlinearity and hysteresis), which is why our validation RMSE is far below Table 3.4.
"""

from __future__ import annotations

import csv
import time
from pathlib import Path
from typing import Callable, Optional

import numpy as np

from .. import _core
from ..finger.model import THESIS_PARAMETERS, Finger
from ..finger.identification import IdentificationResult, identify, save_parameters
from ..plot.finger import plot_identification, plot_pressures, plot_validation
from ..finger.excitation import multisine, ramp, run_on_rig, validation_sine
from ..finger.validation import THESIS_VALIDATION_RMSE, validate
from .report import ChapterReport

TITLE = "Dynamic model: identification and validation (thesis chapter 4, Tables 3.2 and 3.4)"
SEED = 1

Progress = Optional[Callable[[float, float, str], None]]


def _table_csv(path: Path, header: list, rows: list) -> Path:
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(header)
        w.writerows(rows)
    return path


def _fmt(v: float, se: Optional[float] = None) -> str:
    return f"{v:.4g}" if se is None else f"{v:.4g} ± {se:.2g}"


def _logs(rig, out: Path, quick: bool, tick) -> dict:
    """Logs of the three protocols (the thesis ramp, our multisine, the thesis sine), written."""
    logs = {}
    for name, proto in (("ramp", ramp()),
                        ("multisine", multisine(duration=15.0 if quick else 30.0)),
                        ("validation", validation_sine(duration=10.0 if quick else 20.0))):
        logs[name] = run_on_rig(rig, proto)
        logs[name].source = str(out / f"{name}.csv")
        logs[name].write_csv(out / f"{name}.csv")
        tick(f"chapter 4: {name} log")
    return logs


def _identified(logs: dict, out: Path, tick) -> tuple:
    """The thesis method (equation error on the ramp), refined by output error, and ours (the
    multisine); (ramp equation error, ramp output error, multisine output error)."""
    ramp_ee = identify(logs["ramp"], refine=False)
    ramp_oe = identify(logs["ramp"])
    tick("chapter 4: ramp identified")
    ms_oe = identify(logs["multisine"])
    tick("chapter 4: multisine identified")
    save_parameters(ramp_oe, out / "params_ramp.json")
    save_parameters(ms_oe, out / "params_multisine.json")
    return ramp_ee, ramp_oe, ms_oe


def _figures(out: Path, logs: dict, val: dict, ms_oe) -> list:
    """Thesis Figs 3-10 to 3-13 and the identification's fit."""
    return [plot_pressures(logs["validation"].t, logs["validation"].p, out / "fig_3_10_pressure.png"),
            plot_validation(val["multisine, output error"], out / "fig_3_11_to_3_13_validation.png",
                            title="Validation: thesis sine input, multisine-identified model"),
            plot_validation(val["ramp, equation error (thesis method)"],
                            out / "fig_validation_thesis_method.png",
                            title="Validation: thesis sine input, ramp equation-error model"),
            plot_identification(ms_oe, logs["multisine"], out / "fig_identification_multisine.png")]


def _parameter_rows(fits: tuple, true_values: np.ndarray) -> list:
    """One row per parameter: name, unit, Table 3.2, the truth, each fit with its error."""
    ramp_ee, ramp_oe, ms_oe = fits
    thesis_vals = np.r_[THESIS_PARAMETERS["stiffness"], THESIS_PARAMETERS["damping"],
                        THESIS_PARAMETERS["alpha"]]
    units = [u for _, u, _, _ in ms_oe.table()]
    return [[name, units[j], thesis_vals[j], true_values[j],
             ramp_ee.values[j], ramp_ee.std_errors[j],
             ramp_oe.values[j], ramp_oe.std_errors[j],
             ms_oe.values[j], ms_oe.std_errors[j]] for j, name in enumerate(ms_oe.names)]


def _tables(out: Path, rows: list, val: dict, n: int) -> dict:
    t_params = _table_csv(out / "identified_parameters.csv",
                          ["parameter", "unit", "thesis_table_3_2", "rig_truth",
                           "ramp_equation_error", "ramp_equation_error_se",
                           "ramp_output_error", "ramp_output_error_se",
                           "multisine_output_error", "multisine_output_error_se"], rows)
    t_rmse = _table_csv(out / "validation_rmse.csv",
                        ["model"] + [f"rmse_segment_{i + 1}_rad" for i in range(n)],
                        [["thesis Table 3.4 (real rig)", *THESIS_VALIDATION_RMSE]] +
                        [[k, *v.rmse] for k, v in val.items()])
    return {"identified_parameters": t_params, "validation_rmse": t_rmse}


def _checks(ramp_oe, ms_oe, val: dict, true_values: np.ndarray, n: int) -> dict:
    """The "must show" of the identification."""
    def rel(res: IdentificationResult, j: int) -> float:
        return abs(res.values[j] / true_values[j] - 1.0)

    def within(res: IdentificationResult, kinds, tol) -> bool:
        idx = [k * n + i for k in kinds for i in range(n)]
        return all(rel(res, j) <= tol for j in idx)

    def covered(res: IdentificationResult) -> bool:
        return bool(np.all(np.abs(res.values - true_values) <= 3 * res.std_errors))

    ratio = (ramp_oe.values[2 * n:] / ramp_oe.values[:n]) / (true_values[2 * n:] / true_values[:n])
    return {
        "ramp: K and alpha within 5 % of the rig's truth": within(ramp_oe, (0, 2), 0.05),
        "ramp: alpha/K within 1 %": bool(np.all(np.abs(ratio - 1) <= 0.01)),
        "ramp: D flagged as poorly excited": all(f"D_{i + 1}" in ramp_oe.poorly_excited for i in range(n)),
        "ramp: every true value within 3 standard errors": covered(ramp_oe),
        "multisine: K and alpha within 2 %": within(ms_oe, (0, 2), 0.02),
        "multisine: D within 10 %": within(ms_oe, (1,), 0.10),
        "multisine: every true value within 3 standard errors": covered(ms_oe),
        "validation RMSE of the multisine model below Table 3.4":
            bool(np.all(val["multisine, output error"].rmse < np.array(THESIS_VALIDATION_RMSE[:n]))),
    }


def _parameter_lines(rows: list, fits: tuple) -> list[str]:
    """The identified parameters next to Table 3.2, the regressor's condition, the warnings."""
    ramp_ee, ramp_oe, ms_oe = fits
    lines = [
        f"Virtual rig: default configuration (docs/virtual_rig.md), true finger = Table 3.2, seed {SEED}.",
        "Logs: `ramp.csv` (thesis ramp 0.3 -> 1.8 bar at 0.1 bar/s), `multisine.csv` (ours), "
        "`validation.csv` (thesis sine input). Identified parameter files: `params_ramp.json`, "
        "`params_multisine.json`.",
        "",
        "### Identified parameters next to Table 3.2",
        "",
        "| parameter | unit | Table 3.2 | rig truth | ramp, eq. error (thesis method) | ramp, output error | multisine, output error |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(f"| {r[0]} | {r[1]} | {r[2]:.4g} | {r[3]:.4g} | {_fmt(r[4], r[5])} | "
                     f"{_fmt(r[6], r[7])} | {_fmt(r[8], r[9])} |")
    lines += ["", f"Condition number of the column-normalised regressor (eq. 3-22): ramp "
              f"{ramp_ee.condition_number:.3g}, multisine {ms_oe.condition_number:.3g}. "
              f"Output-error residual RMS [rad]: ramp {np.round(ramp_oe.residual_rms, 5).tolist()}, "
              f"multisine {np.round(ms_oe.residual_rms, 5).tolist()}.", ""]
    lines += [f"- ramp: {w}" for w in ramp_oe.warnings] + [f"- multisine: {w}" for w in ms_oe.warnings]
    return lines


def _validation_lines(val: dict, n: int, seconds: float) -> list[str]:
    """The validation RMSE next to Table 3.4, why ours is lower, the figures."""
    lines = ["", "Standard errors: sandwich covariance with the residuals' own (smoothed) power spectrum "
             "as their correlation, plus the propagated pressure-sensor noise "
             "(docs/identification.md).", "",
             "### Validation RMSE next to Table 3.4 (thesis sine input, first 0.5 s excluded)", "",
             "| model | " + " | ".join(f"segment {i + 1} [rad]" for i in range(n)) + " |",
             "|---|" + "---|" * n,
             "| thesis Table 3.4 (real rig) | " + " | ".join(f"{v:.4f}" for v in THESIS_VALIDATION_RMSE[:n]) + " |"]
    for k, v in val.items():
        lines.append(f"| {k} | " + " | ".join(f"{x:.4f}" for x in v.rmse) + " |")
    lines += ["", "Our RMSE is far below the thesis's because the virtual rig's finger *is* a PCC "
              "finger: what remains is sensor noise and quantisation. The real rig's larger error "
              "(segment 2 especially) comes from effects the virtual rig does not model.", "",
              "![pressures](fig_3_10_pressure.png)", "",
              "![validation](fig_3_11_to_3_13_validation.png)", "",
              "![validation, thesis method](fig_validation_thesis_method.png)", "",
              "![identification](fig_identification_multisine.png)", "",
              f"Tables: `identified_parameters.csv`, `validation_rmse.csv`. "
              f"Run time {seconds:.1f} s."]
    return lines


def _ticker(progress: Progress, total: float):
    """A callable ``tick(label)`` reporting one more of ``total`` steps to ``progress``."""
    done = [0]

    def tick(label: str) -> None:
        done[0] += 1
        if progress:
            progress(done[0], total, label)

    return tick


def run(out: Path, *, quick: bool = False, progress: Progress = None) -> ChapterReport:
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    tick = _ticker(progress, 8.0)
    t_start = time.perf_counter()
    truth = Finger.thesis()
    n = truth.n
    true_values = np.r_[truth.stiffness, truth.damping, truth.alpha]
    logs = _logs(_core.VirtualRig(truth, None, SEED), out, quick, tick)
    fits = ramp_ee, ramp_oe, ms_oe = _identified(logs, out, tick)
    # Validation with the thesis sine (Table 3.4), each identified model and the truth.
    models = {"ramp, equation error (thesis method)": ramp_ee.finger,
              "ramp, output error": ramp_oe.finger,
              "multisine, output error": ms_oe.finger,
              "rig truth": truth}
    val = {k: validate(logs["validation"], f, skip=0.5) for k, f in models.items()}
    tick("chapter 4: validated")
    figs = _figures(out, logs, val, ms_oe)
    tick("chapter 4: figures")
    rows = _parameter_rows(fits, true_values)
    tables = _tables(out, rows, val, n)
    checks = _checks(ramp_oe, ms_oe, val, true_values, n)
    tick("chapter 4: tables")
    lines = _parameter_lines(rows, fits) + _validation_lines(val, n, time.perf_counter() - t_start)
    return ChapterReport(chapter=4, title=TITLE, markdown="\n".join(lines), tables=tables,
                         figures=figs, checks=checks)
