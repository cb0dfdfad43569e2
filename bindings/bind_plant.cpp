// softgrip._core.VirtualRig (plant layer): the virtual rig configured from a dict of
// documented keys, and one-call open-loop protocol runs.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <cmath>
#include <memory>

#include "convert.hpp"
#include "finger_handle.hpp"
#include "registry.hpp"
#include "rig_handle.hpp"
#include "settings_dict.hpp"
#include "softgrip/plant/virtual_rig.hpp"

namespace softgrip::py_bind {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// ---- config dict <-> VirtualRigConfig: both from the settings table ---------------------------

VirtualRigConfig parseConfig(py::object cfg, py::object seed) {
  VirtualRigConfig c;
  if (!cfg.is_none()) readSettings(cfg, virtualRigSettings(), c, "VirtualRig config");
  if (!seed.is_none()) c.seed = seed.cast<std::uint64_t>();
  try {
    c.validate();
  } catch (const InvalidRigConfig& e) {
    throw py::value_error(e.what());
  }
  return c;
}

py::dict configDict(const VirtualRigConfig& c) { return settingsDict(c, virtualRigSettings()); }

// Log of an open-loop protocol: row k is the reading at t_k and the command sent at t_k.
template <class Rig>
py::dict runProtocol(Rig& rig, const MatrixXd& P) {
  const Eigen::Index K = P.rows();
  const int n = static_cast<int>(P.cols());
  VectorXd t(K);
  MatrixXd q(K, n), p(K, n), qt(K, n), dqt(K, n), pc(K, n), tip(K, 2), f(K, 2), cam(K, 2);
  VectorXd cam_t(K), cell(K);
  Eigen::VectorXi cam_valid(K);
  {
    py::gil_scoped_release release;
    using V = std::decay_t<decltype(rig.q())>;
    V cmd(n);
    for (Eigen::Index k = 0; k < K; ++k) {
      const auto& m = rig.measurement();
      t[k] = m.t;
      q.row(k) = m.q.transpose();
      p.row(k) = m.p.transpose();
      qt.row(k) = rig.q().transpose();
      dqt.row(k) = rig.dq().transpose();
      pc.row(k) = rig.chamberPressure().transpose();
      tip.row(k) = rig.tip().transpose();
      f.row(k) = rig.tipForce().transpose();
      cam.row(k) = m.tips[0].x.transpose();
      cam_t[k] = m.tips[0].t;
      cam_valid[k] = m.tips[0].valid ? 1 : 0;
      cell[k] = rig.loadCellReading();
      cmd = P.row(k).transpose();
      rig.setCommand(cmd);
      rig.advance();
    }
  }
  py::dict out;
  out["t"] = t;
  out["p_cmd"] = P;
  out["p"] = p;
  out["q"] = q;
  out["q_true"] = qt;
  out["dq_true"] = dqt;
  out["p_chamber"] = pc;
  out["tip"] = tip;
  out["f_tip"] = f;
  out["tip_camera"] = cam;          // latest released camera sample (NaN when lost)
  out["tip_camera_t"] = cam_t;      // its capture time [s]
  out["tip_camera_valid"] = cam_valid;
  out["load_cell"] = cell;          // load cell reading [N]
  return out;
}

using RigClass = py::class_<RigHandle>;

RigClass bindRigCommands(py::module_& m) {
  RigClass c(m, "VirtualRig", R"doc(
The virtual test rig (docs/virtual_rig.md): a true finger behind valves and sensors.

VirtualRig(finger, config=None, seed=None)

config: dict of the keys of softgrip._core.rig_settings() (docs/virtual_rig.md, generated
from the same table): sample_rate [Hz], time_constant [s], rate_limit [bar/s], p_max [bar],
the flex and pressure sensor chain, nested obstacle, force, load_cell and camera dicts,
base/junction_compliance, seed, integrator, substeps.
Unknown keys raise KeyError naming them; bad values raise ValueError naming the key.
See softgrip._core.default_rig_config() and docs/virtual_rig.md for defaults.
)doc");
  c.def(py::init([](const FingerHandle& f, py::object cfg, py::object seed) {
             auto h = std::make_unique<RigHandle>(f, parseConfig(cfg, seed));
             return h;
           }),
           py::arg("finger"), py::arg("config") = py::none(), py::arg("seed") = py::none())
      .def_property_readonly("n", [](const RigHandle& h) { return h.n; })
      .def("reset", [](RigHandle& h, py::handle q0) {
             const VectorXd q = vectorArg(q0, h.n, "q0");
             h.visit([&](auto& r) { r.reset(q); });
           }, py::arg("q0"), "Rest at q0 [rad], t = 0, chambers vented, filters settled, noise reseeded.")
      .def("set_command", [](RigHandle& h, py::handle p) {
             const VectorXd v = vectorArg(p, h.n, "p_cmd");
             h.visit([&](auto& r) { r.setCommand(v); });
           }, py::arg("p_cmd"), "Valve command [bar], held until the next call.")
      .def("advance", [](RigHandle& h, int periods) {
             if (periods < 0) throw py::value_error("periods: expected >= 0");
             h.visit([&](auto& r) { for (int k = 0; k < periods; ++k) r.advance(); });
           }, py::arg("periods") = 1, "Advance by whole sample periods.");
  return c;
}

void bindRigReadings(RigClass& c) {
  c.def_property_readonly("measurement", [](const RigHandle& h) {
             return h.visit([](const auto& r) {
               const auto& m = r.measurement();
               return py::make_tuple(m.t, VectorXd(m.q), VectorXd(m.p));
             });
           }, "Latest reading (t [s], q [rad], p [bar]).")
      .def_property_readonly("time", [](const RigHandle& h) { return h.visit([](const auto& r) { return r.time(); }); })
      .def_property_readonly("q", [](const RigHandle& h) { return h.visit([](const auto& r) { return VectorXd(r.q()); }); }, "true angles [rad]")
      .def_property_readonly("dq", [](const RigHandle& h) { return h.visit([](const auto& r) { return VectorXd(r.dq()); }); })
      .def_property_readonly("chamber_pressure", [](const RigHandle& h) { return h.visit([](const auto& r) { return VectorXd(r.chamberPressure()); }); })
      .def_property_readonly("tip", [](const RigHandle& h) { return h.visit([](const auto& r) { return Eigen::Vector2d(r.tip()); }); })
      .def_property_readonly("tip_force", [](const RigHandle& h) { return h.visit([](const auto& r) { return Eigen::Vector2d(r.tipForce()); }); })
      .def_property_readonly("base_deflection", [](const RigHandle& h) { return h.visit([](const auto& r) { return r.baseDeflection(); }); })
      .def_property_readonly("junction_deflection", [](const RigHandle& h) { return h.visit([](const auto& r) { return r.junctionDeflection(); }); })
      .def_property_readonly("load_cell_reading", [](const RigHandle& h) { return h.visit([](const auto& r) { return r.loadCellReading(); }); }, "load cell force + noise [N]")
      .def_property_readonly("load_cell_force", [](const RigHandle& h) { return h.visit([](const auto& r) { return r.loadCellForce(); }); }, "true normal force on the load cell [N]")
      .def_property_readonly("camera_sample", [](const RigHandle& h) {
             return h.visit([](const auto& r) {
               const TipSample& s = r.measurement().tips[0];
               return py::make_tuple(s.t, Eigen::Vector2d(s.x), s.valid, s.seq);
             });
           }, "Latest released camera sample (capture time [s], tip [m], valid, seq).")
      .def_property_readonly("substeps", [](const RigHandle& h) { return h.visit([](const auto& r) { return r.substeps(); }); })
      .def_property_readonly("period", [](const RigHandle& h) { return h.visit([](const auto& r) { return r.config().period(); }); })
      .def_property_readonly("config", [](const RigHandle& h) { return h.visit([](const auto& r) { return configDict(r.config()); }); });
}

void bindRigOverridesAndRun(RigClass& c) {
  c.def("override_flex", [](RigHandle& h, int i, double v) {
             if (i < 0 || i >= h.n) throw py::index_error("override_flex: channel out of range");
             h.visit([&](auto& r) { r.overrideFlex(i, v); });
           }, py::arg("channel"), py::arg("value"))
      .def("override_pressure", [](RigHandle& h, int i, double v) {
             if (i < 0 || i >= h.n) throw py::index_error("override_pressure: channel out of range");
             h.visit([&](auto& r) { r.overridePressure(i, v); });
           }, py::arg("channel"), py::arg("value"))
      .def("clear_overrides", [](RigHandle& h) { h.visit([](auto& r) { r.clearOverrides(); }); })
      .def("run", [](RigHandle& h, py::handle p_cmd) {
             const MatrixXd P = matrixArg(p_cmd, -1, h.n, "p_cmd");
             return h.visit([&](auto& r) { return runProtocol(r, P); });
           }, py::arg("p_cmd"), R"doc(
Run an open-loop protocol from the current state: p_cmd (k, n) [bar], row j sent at the j-th
period. Returns a dict of arrays, row j at time t_j: t, p_cmd, p (measured), q (measured),
and the truth q_true, dq_true, p_chamber (k, n), tip, f_tip (k, 2); the camera's latest
sample tip_camera (k, 2) with tip_camera_t, tip_camera_valid (k,), and load_cell (k,) [N].)doc");
}

void bindRigSettings(py::module_& m) {
  m.def("default_rig_config", []() { return configDict(VirtualRigConfig{}); },
        "The virtual rig's default configuration as a dict (documented in docs/virtual_rig.md).");
  m.def("rig_settings", []() { return settingsTable(virtualRigSettings()); },
        "The virtual rig's settings table: {'fields': [{name, kind, unit, default, lo, hi, lo_open, "
        "hi_open, requirement, doc, choices, per_segment, none_means_never}], 'groups': [{name, doc, "
        "enabled_when_given}]} (plant/virtual_rig_config.hpp; docs/virtual_rig.md is generated from it).");
}

void bindPlant(py::module_& m) {
  RigClass rig = bindRigCommands(m);
  bindRigReadings(rig);
  bindRigOverridesAndRun(rig);
  bindRigSettings(m);
}

const RegisterBinder reg(10, &bindPlant);

}  // namespace

}  // namespace softgrip::py_bind
