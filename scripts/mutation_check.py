#!/usr/bin/env python3
"""Mutation check: does the test suite bite where the docs make claims?

Each mutant is a one-line source patch that reintroduces a plausible bug (an allocation in a
control step, a wrong adaptation sign, a lost force estimate, a wrong standard error...). The
script copies the repository (tracked files, with uncommitted edits) to a scratch directory,
builds what the tests need there, and for every mutant: applies the patch, rebuilds, runs the
named test, expects it to FAIL, and restores the file. Before the mutants it runs every named
test on the unmutated copy, which must PASS (else a "killed" mutant would prove nothing).

    python scripts/mutation_check.py                 # all mutants
    python scripts/mutation_check.py --list          # names only
    python scripts/mutation_check.py -k sign -k kd   # mutants whose name contains a word
    python scripts/mutation_check.py --scratch DIR   # reuse a scratch copy (incremental build)

Exit status 0 when every mutant was killed, 1 when one survived (or the baseline failed).
The Python tests run with the interpreter that runs this script (it needs numpy, scipy,
pytest, pybind11); the scratch copy's freshly built `_core` is put first on sys.path.
Time: dominated by the builds (see docs/testing.md).

To add a mutant, append a Mutant(name, file, old, new, test) to MUTANTS: `old` must occur
exactly once in `file`; `test` is a key of TESTS (a build target and a command).
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


@dataclass(frozen=True)
class Test:
    target: str          # CMake target to build first ("" for none beyond _core)
    command: tuple       # run in the scratch copy; {build} and {python} are substituted


#: tests/cpp/<layer>/ of each GoogleTest executable (the build tree mirrors the sources).
GTEST_DIRS = {"test_control": "control", "test_model_no_alloc": "model", "test_model": "model",
              "test_plant": "plant", "test_rig_loop": "rt", "test_io": "io", "test_rig_loop_scripted": "rt",
              "test_rt": "rt", "test_core": "core",
              "test_rig_config": "apps",
              "test_heap_allocations": ""}


def gtest(target: str, name_filter: str) -> Test:
    exe = "/".join(filter(None, ("{build}/tests/cpp", GTEST_DIRS[target], target)))
    return Test(target, (exe, f"--gtest_filter={name_filter}", "--gtest_brief=1"))


def pytest_(node: str) -> Test:
    return Test("_core", ("{python}", "-m", "pytest", "-q", "-x", "-p", "no:cacheprovider",
                          node))


TESTS = {
    "adaptive-no-alloc": gtest("test_control", "AdaptiveSlidingController.StepDoesNotAllocate"),
    "pid-no-alloc": gtest("test_control", "PidController.StepDoesNotAllocate"),
    "pid-defaults": gtest("test_control", "PidController.DefaultsAreTable42WithKdPerSegment"),
    "model-no-alloc": gtest("test_model_no_alloc", "NoAllocation.*"),
    "closed-loop-no-alloc": gtest("test_control",
                                  "ClosedLoop.AllocatesNothingPerPeriodForFixedAndDynamicSize"),
    "rig-loop-no-alloc": gtest("test_rig_loop", "RigLoop.AllocationsDoNotGrowWithThePeriodsRun"),
    "lyapunov-wrong-estimates": gtest(
        "test_control", "AdaptiveSlidingController.LyapunovFunctionIsNonIncreasingWithWrongEstimates"),
    "lyapunov-tip-force": gtest(
        "test_control", "AdaptiveSlidingController.LyapunovFunctionIsNonIncreasingUnderAConstantTipForce"),
    "cartesian-torque-bias": gtest(
        "test_control", "CartesianAdaptive.TheTorqueBiasKeepsLyapunovAndCancelsAConstantTorque"),
    "chapter5": pytest_("tests/python/test_chapter5.py"),
    "scripted-clean": gtest("test_rig_loop_scripted", "RigLoopScripted.CleanStream*"),
    "scripted-stamp-past": gtest("test_rig_loop_scripted", "RigLoopScripted.OneFrameStampedInThePast*"),
    "scripted-frozen": gtest("test_rig_loop_scripted", "RigLoopScripted.FrozenBoardRepeatingOneFrame*"),
    "scripted-reorder": gtest("test_rig_loop_scripted", "RigLoopScripted.ReorderedFramesAreLateNotLost"),
    "scripted-foreign": gtest("test_rig_loop_scripted", "RigLoopScripted.ForeignVersionFrameMidRun*"),
    "scripted-stall": gtest("test_rig_loop_scripted", "RigLoopScripted.HostStallLongerThanTheWatchdog*"),
    "scripted-vent": gtest("test_rig_loop_scripted", "RigLoopScripted.EveryWayOutSendsVent*"),
    "scripted-reference": gtest("test_rig_loop_scripted", "RigLoopScripted.NonFiniteReference*"),
    "core-rules": gtest("test_core", "*"),
    "one-period": gtest("test_rig_config", "OnePeriod.*"),
    "reserved-status": gtest("test_io", "FrameCodec.SensorFrameWithAReservedStatusBitIsABadField"),
    "channel-count": gtest("test_io", "FrameCodec.ChannelCountAbove16IsABadFieldAndOneDisagreeingWithLenABadLength"),
    "can-groups": gtest("test_io", "CanMapping.ASampleMissingAGroupOrWithAnExtraOneIsRejected"),
    "board-channels": gtest("test_rig_loop_scripted", "RigLoopScripted.ABoardWithFewerChannelsThanTheSegmentsUseIsRefused"),
    "se-calibration": pytest_(
        "tests/python/test_identification.py::test_standard_errors_are_calibrated_over_seeds"),
    "equation-error-exact": pytest_(
        "tests/python/test_identification.py::"
        "test_equation_error_recovers_exact_parameters_from_exact_derivatives"),
    "sweep-batching": pytest_("tests/python/test_sweep_batching.py"),
}


@dataclass(frozen=True)
class Mutant:
    name: str
    file: str
    old: str
    new: str
    test: str


ASC = "cpp/src/control/adaptive_sliding_controller.cpp"
SWEEP_RUNNER = "python/softgrip/study/runner.py"
BATCHES = "    return [indices[k:k + size] for k in range(0, len(indices), size)]\n"
MUTANTS = [
    # --- no allocation in a control step (a dynamic Eigen temporary, as issue 9 names it)
    Mutant("adaptive step allocates (Eigen temporary)", ASC,
           "ytheta_.noalias() = Y.transpose() * s_eff_;",
           "ytheta_ = Eigen::VectorXd(Y.transpose() * s_eff_);", "adaptive-no-alloc"),
    Mutant("pid step allocates (std::vector)", "cpp/src/control/pid_controller.cpp",
           "const Vec<N>& p = alloc_.allocate(tau_, dt);",
           "const Vec<N>& p = alloc_.allocate(tau_, dt + 0.0 * std::vector<double>(4, 0.0)[1]);",
           "pid-no-alloc"),
    Mutant("ros2 step allocates (Eigen temporary)", "cpp/include/softgrip/model/ros2.hpp",
           "kv = llt_.solve(rhs_);", "kv = Eigen::VectorXd(llt_.solve(rhs_));", "model-no-alloc"),
    Mutant("closed loop copies the signals through a VectorXd",
           "cpp/include/softgrip/control/closed_loop.hpp",
           "log.signals.row(k) = controller.signals().values().transpose();",
           "log.signals.row(k) = Eigen::VectorXd(controller.signals().values()).transpose();",
           "closed-loop-no-alloc"),
    Mutant("rig loop copies the signals through a VectorXd", "cpp/include/softgrip/rt/log_writer.hpp",
           "for (int i = 0; i < n; ++i) row.signal[i] = s[i];",
           "const Eigen::VectorXd v = s.values();\n  for (int i = 0; i < n; ++i) row.signal[i] = v[i];",
           "rig-loop-no-alloc"),
    # --- the adaptation laws' signs (eqs. 4-8, 4-9): V (4-11) must then grow
    Mutant("theta_hat' sign flipped (4-9)", ASC,
           "theta_hat_ -= dt * Ld_.cwiseProduct(ytheta_);",
           "theta_hat_ += dt * Ld_.cwiseProduct(ytheta_);", "lyapunov-wrong-estimates"),
    Mutant("F_hat' sign flipped (4-8)", ASC,
           "f_hat_ += dt * Lf_.cwiseProduct(js);",
           "f_hat_ -= dt * Lf_.cwiseProduct(js);", "lyapunov-tip-force"),
    Mutant("d_hat' sign flipped (the Cartesian joint torque bias)", "cpp/src/control/cartesian_adaptive_controller.cpp",
           "d_hat_ -= dt * Gd_.cwiseProduct(s_eff_);",
           "d_hat_ += dt * Gd_.cwiseProduct(s_eff_);", "cartesian-torque-bias"),
    Mutant("d_hat left out of the Cartesian torque", "cpp/src/control/cartesian_adaptive_controller.cpp",
           "  tau_ += d_hat_;\n", "", "cartesian-torque-bias"),
    # --- broken controllers on chapter 5 (docs/control.md's table and rankings)
    Mutant("no parameter adaptation (Ld = 0)", ASC,
           "adapt_parameters_(g.adapt_parameters)", "adapt_parameters_(false)", "chapter5"),
    Mutant("no force estimate", ASC,
           "estimate_force_(g.estimate_force)", "estimate_force_(false)", "chapter5"),
    Mutant("PID kd = 0 (C++ default)", "cpp/include/softgrip/control/pid_controller.hpp",
           "(Eigen::VectorXd(2) << 0.004, 0.0005).finished();",
           "(Eigen::VectorXd(2) << 0.0, 0.0).finished();", "pid-defaults"),
    Mutant("PID kd = 0 (the C++ default, which Python's PID_GAINS reads)",
           "cpp/include/softgrip/control/pid_controller.hpp",
           "(Eigen::VectorXd(2) << 0.004, 0.0005).finished();",
           "(Eigen::VectorXd(2) << 0.0, 0.0).finished();", "chapter5"),
    Mutant("adaptive Kv = 0 (no velocity feedback)", ASC,
           "tau_ -= Kv_.cwiseProduct(edq_) + Kp_.cwiseProduct(eq_);",
           "tau_ -= Kp_.cwiseProduct(eq_);", "chapter5"),
    # --- the rig loop: the board must not steer the safety layer (issue 8)
    Mutant("board time compared unsigned (a step back reads as ~71 min ahead)",
           "cpp/src/rt/frame_admission.cpp",
           "const std::int64_t advance = static_cast<std::int32_t>(board_time_us - last_time_us_);",
           "const std::int64_t advance = static_cast<std::uint32_t>(board_time_us - last_time_us_);",
           "scripted-stamp-past"),
    Mutant("slope limit on a dt the host did not measure (the watchdog every period)",
           "cpp/src/rt/rig_loop.cpp",
           "const std::int64_t since = std::min(wake - last_command_ns_, watchdog_.timeoutNs());",
           "const std::int64_t since = watchdog_.timeoutNs();", "scripted-clean"),
    Mutant("refused frames feed the watchdog", "cpp/src/rt/rig_loop.cpp",
           "(f->status & io::kAdcOverrun) != 0) ==\n          Admission::Admitted) {",
           "(f->status & io::kAdcOverrun) != 0) !=\n          Admission::AdcOverrun) {",
           "scripted-frozen"),
    Mutant("a reordered frame stays counted lost", "cpp/src/rt/frame_admission.cpp",
           "    --n_.lost;  // it was late, not lost", "", "scripted-reorder"),
    Mutant("foreign version mid-run reported as a ProtocolError", "cpp/src/rt/rig_loop.cpp",
           "return setFault(Fault::Version, wake, \"CRC-valid frame", "return setFault(Fault::Protocol, wake, \"CRC-valid frame",
           "scripted-foreign"),
    Mutant("controller stepped on a dt beyond the watchdog", "cpp/src/rt/rig_loop.cpp",
           "if (advance_us * 1000 > watchdog_.timeoutNs()) {", "if (false) {", "scripted-stall"),
    Mutant("Vent sent once, not three times", "cpp/src/rt/rig_loop.cpp",
           "for (int k = 0; k < 3; ++k) {", "for (int k = 0; k < 1; ++k) {", "scripted-vent"),
    Mutant("rig loop without the supervisor the simulator runs", "cpp/src/rt/rig_loop.cpp",
           "period_.emplace(controller, reference, &supervisor_);",
           "period_.emplace(controller, reference, nullptr);", "one-period"),
    Mutant("rig loop's controller time from a product (one ulp off the simulator's)", "cpp/src/rt/rig_loop.cpp",
           "m_.t = static_cast<std::uint32_t>(frame_.board_time_us - board_t0_us_) / 1e6;",
           "m_.t = static_cast<std::uint32_t>(frame_.board_time_us - board_t0_us_) * 1e-6;", "one-period"),
    Mutant("a non-finite reference reported as a SensorFault", "cpp/src/rt/rig_loop.cpp",
           "why == ControllerFault::NonFiniteReference ? Fault::Reference : Fault::Sensor",
           "Fault::Sensor", "scripted-reference"),
    Mutant("+inf command saturated to p_max instead of vented", "cpp/include/softgrip/core/pressure_limits.hpp",
           "if (!std::isfinite(p_bar)) return 0.0;", "if (std::isnan(p_bar)) return 0.0;", "core-rules"),
    Mutant("low-pass coefficient as 1 - exp (cancels at small f_c dt)", "cpp/include/softgrip/core/lowpass.hpp",
           "-std::expm1(-2.0 * M_PI * cutoff_hz * dt)", "1.0 - std::exp(-2.0 * M_PI * cutoff_hz * dt)",
           "core-rules"),
    Mutant("reserved status bits accepted", "cpp/src/io/frame_codec.cpp",
           "if (m.status & ~kStatusDefined) return false;", "", "reserved-status"),
    Mutant("channel count trusted: not checked against len", "cpp/src/io/frame_codec.cpp",
           "return n == payloadSize(type, channels) ? Reject::None : Reject::BadLength;", "return Reject::None;",
           "channel-count"),
    Mutant("channel count above 16 accepted", "cpp/src/io/frame_codec.cpp",
           "if (!validChannels(channels)) return Reject::BadField;", "", "channel-count"),
    Mutant("CAN sample with a group beyond its channel count accepted", "cpp/src/io/can_mapping.cpp",
           "if (flex != all || pressure != all) return reject();",
           "if ((flex & all) != all || (pressure & all) != all) return reject();", "can-groups"),
    Mutant("board channel count check off by one", "cpp/src/rt/rig_loop.cpp",
           "if (want[k] >= have[k])", "if (want[k] > have[k])", "board-channels"),
    # --- identification
    Mutant("output-error standard errors 2x too large", "python/softgrip/finger/identification.py",
           "se = np.sqrt(np.maximum(np.diag(cov), 0.0))\n    rms",
           "se = 2.0 * np.sqrt(np.maximum(np.diag(cov), 0.0))\n    rms", "se-calibration"),
    Mutant("output-error standard errors 2x too small", "python/softgrip/finger/identification.py",
           "se = np.sqrt(np.maximum(np.diag(cov), 0.0))\n    rms",
           "se = 0.5 * np.sqrt(np.maximum(np.diag(cov), 0.0))\n    rms", "se-calibration"),
    Mutant("equation error: known part with the wrong sign", "python/softgrip/finger/identification.py",
           "b = -known_part[:, i]", "b = known_part[:, i]", "equation-error-exact"),
    # --- the sweep: every run exactly once (issue 27)
    Mutant("sweep batcher drops a trailing partial batch", SWEEP_RUNNER, BATCHES,
           BATCHES.replace("range(0, len(indices), size)", "range(0, len(indices) - size + 1, size)"),
           "sweep-batching"),
    Mutant("sweep batcher sends the last batch twice", SWEEP_RUNNER, BATCHES,
           BATCHES.replace("return [", "return (lambda b: b + b[-1:])([").rstrip() + ")\n", "sweep-batching"),
    Mutant("resumed sweep runs the finished runs again", SWEEP_RUNNER,
           "done = store.done_runs() if store is not None and resume else set()", "done = set()",
           "sweep-batching"),
]


def run(cmd, cwd, log, env=None) -> int:
    with open(log, "a") as fh:
        fh.write(f"\n$ {' '.join(map(str, cmd))}\n")
        fh.flush()
        return subprocess.call(list(map(str, cmd)), cwd=cwd, stdout=fh, stderr=subprocess.STDOUT,
                               env=env)


def copy_repo(dest: Path) -> None:
    files = subprocess.run(["git", "ls-files", "-z"], cwd=REPO, check=True,
                           capture_output=True).stdout.decode().split("\0")
    for f in filter(None, files):
        src = REPO / f
        if not src.is_file():  # deleted in the working tree
            continue
        dst = dest / f
        dst.parent.mkdir(parents=True, exist_ok=True)
        if not dst.exists() or dst.read_bytes() != src.read_bytes():
            shutil.copy2(src, dst)


class Scratch:
    def __init__(self, root: Path, jobs: int, log: Path):
        self.root, self.build, self.jobs, self.log = root, root / "build", jobs, log

    def configure(self) -> None:
        if (self.build / "build.ninja").exists():
            return
        cmd = ["cmake", "-S", self.root, "-B", self.build, "-G", "Ninja",
               "-DCMAKE_BUILD_TYPE=Release", "-DSOFTGRIP_BUILD_TESTS=ON",
               "-DSOFTGRIP_BUILD_PYTHON=ON", "-DSOFTGRIP_BUILD_APPS=ON",
               "-DSOFTGRIP_BUILD_BENCH=OFF", f"-DPython_EXECUTABLE={sys.executable}"]
        try:
            import pybind11
            cmd.append(f"-Dpybind11_DIR={pybind11.get_cmake_dir()}")
        except ImportError:
            pass
        if run(cmd, self.root, self.log) != 0:
            sys.exit(f"cmake configure failed, see {self.log}")

    def build_target(self, target: str) -> bool:
        ok = run(["cmake", "--build", self.build, "-j", self.jobs, "--target", target],
                 self.root, self.log) == 0
        if ok and target == "_core":  # the package imports softgrip._core from python/softgrip
            for so in (self.build / "bindings").glob("_core*.so"):
                shutil.copy2(so, self.root / "python" / "softgrip" / so.name)
        return ok

    def run_test(self, test: Test) -> tuple[str, float]:
        """'pass', 'fail' or 'build error', and seconds spent."""
        t0 = time.monotonic()
        if not self.build_target(test.target):
            return "build error", time.monotonic() - t0
        cmd = [c.format(build=self.build, python=sys.executable) for c in test.command]
        env = dict(os.environ, PYTHONPATH=str(self.root / "python"), MPLBACKEND="Agg")
        rc = run(cmd, self.root, self.log, env)
        return ("pass" if rc == 0 else "fail"), time.monotonic() - t0


def apply(root: Path, m: Mutant) -> str:
    path = root / m.file
    text = path.read_text()
    if text.count(m.old) != 1:
        raise SystemExit(f"mutant '{m.name}': the text to replace occurs {text.count(m.old)} "
                         f"times in {m.file} (expected once); update MUTANTS")
    path.write_text(text.replace(m.old, m.new))
    return text


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--scratch", type=Path, help="scratch copy to (re)use (default: a temp dir)")
    ap.add_argument("-k", action="append", default=[], help="only mutants whose name contains this")
    ap.add_argument("-j", "--jobs", default="2", help="build jobs")
    ap.add_argument("--list", action="store_true")
    args = ap.parse_args()
    mutants = [m for m in MUTANTS if not args.k or any(k in m.name for k in args.k)]
    if args.list:
        for m in mutants:
            print(f"{m.name:45s} {m.file}  ->  {m.test}")
        return 0
    root = args.scratch or Path(tempfile.mkdtemp(prefix="softgrip-mutation-"))
    root.mkdir(parents=True, exist_ok=True)
    log = root / "mutation_check.log"
    print(f"scratch copy: {root} (log: {log})", flush=True)
    copy_repo(root)
    for m in mutants:  # patched text must be valid before anything is built
        if (root / m.file).read_text().count(m.old) != 1:
            raise SystemExit(f"mutant '{m.name}': text not found exactly once in {m.file}")
    scratch = Scratch(root, args.jobs, log)
    scratch.configure()
    t_start = time.monotonic()

    baseline_ok = True
    for key in sorted({m.test for m in mutants}):
        result, secs = scratch.run_test(TESTS[key])
        print(f"baseline  {key:28s} {result:12s} {secs:6.0f} s", flush=True)
        baseline_ok &= result == "pass"
    if not baseline_ok:
        print(f"a named test fails without any mutant: fix that first ({log})")
        return 1

    rows = []
    for m in mutants:
        original = apply(root, m)
        try:
            result, secs = scratch.run_test(TESTS[m.test])
        finally:
            (root / m.file).write_text(original)
        killed = result in ("fail", "build error")
        rows.append((m.name, m.test, "killed" if result == "fail" else
                     ("killed (build error)" if result == "build error" else "SURVIVED"), secs))
        print(f"mutant    {m.name:45s} {rows[-1][2]:10s} {secs:6.0f} s", flush=True)
        if not killed:
            baseline_ok = False
    print()
    print("| mutant | test | result | seconds |")
    print("|---|---|---|---|")
    for name, test, result, secs in rows:
        print(f"| {name} | {test} | {result} | {secs:.0f} |")
    print(f"\n{sum(r[2].startswith('killed') for r in rows)} of {len(rows)} mutants killed, "
          f"{time.monotonic() - t_start:.0f} s after configure")
    return 0 if baseline_ok else 1


if __name__ == "__main__":
    sys.exit(main())
