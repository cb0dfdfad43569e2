// softgrip._core.VirtualRig (plant layer): the virtual rig configured from a dict of
// documented keys, and one-call open-loop protocol runs.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <cmath>
#include <memory>
#include <set>

#include "convert.hpp"
#include "finger_handle.hpp"
#include "registry.hpp"
#include "rig_config_dict.hpp"
#include "rig_handle.hpp"
#include "softgrip/plant/virtual_rig.hpp"

namespace softgrip::py_bind {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// ---- config dict <-> VirtualRigConfig ------------------------------------------------------

void refuseUnknown(const py::dict& d, const std::set<std::string>& known, const std::string& where) {
  for (auto item : d) {
    const std::string key = py::str(item.first);
    if (!known.count(key)) {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      throw py::key_error(where + ": unknown key '" + key + "'; expected one of: " + list);
    }
  }
}

double number(py::handle v, const std::string& key) {
  try {
    if (py::isinstance<py::bool_>(v)) throw py::cast_error();
    return v.cast<double>();
  } catch (const py::cast_error&) {
    throw py::value_error("VirtualRig config: " + key + ": expected a number, got " +
                          std::string(py::str(py::type::of(v).attr("__name__"))));
  }
}

Vec2 vec2(py::handle v, const std::string& key) {
  return Vec2(vectorArg(v, 2, key.c_str()));
}

void parseObstacle(const py::dict& d, ObstacleConfig& o) {
  refuseUnknown(d, {"enabled", "point", "normal", "stiffness", "damping"}, "VirtualRig config 'obstacle'");
  o.enabled = true;  // giving an obstacle enables it unless said otherwise
  if (d.contains("enabled")) o.enabled = d["enabled"].cast<bool>();
  if (d.contains("point")) o.point = vec2(d["point"], "obstacle.point");
  if (d.contains("normal")) o.normal = vec2(d["normal"], "obstacle.normal");
  if (d.contains("stiffness")) o.stiffness = number(d["stiffness"], "obstacle.stiffness");
  if (d.contains("damping")) o.damping = number(d["damping"], "obstacle.damping");
}

void parseLoadCell(const py::dict& d, LoadCellConfig& o) {
  refuseUnknown(d, {"enabled", "point", "normal", "stiffness", "damping", "noise"}, "VirtualRig config 'load_cell'");
  if (d.contains("enabled")) o.enabled = d["enabled"].cast<bool>();
  if (d.contains("point")) o.point = vec2(d["point"], "load_cell.point");
  if (d.contains("normal")) o.normal = vec2(d["normal"], "load_cell.normal");
  if (d.contains("stiffness")) o.stiffness = number(d["stiffness"], "load_cell.stiffness");
  if (d.contains("damping")) o.damping = number(d["damping"], "load_cell.damping");
  if (d.contains("noise")) o.noise = number(d["noise"], "load_cell.noise");
}

void parseCamera(const py::dict& d, CameraConfig& o) {
  refuseUnknown(d, {"enabled", "rate", "latency", "noise", "drop_probability", "dropout_start", "dropout_end"},
                "VirtualRig config 'camera'");
  if (d.contains("enabled")) o.enabled = d["enabled"].cast<bool>();
  if (d.contains("rate")) o.rate = number(d["rate"], "camera.rate");
  if (d.contains("latency")) o.latency = number(d["latency"], "camera.latency");
  if (d.contains("noise")) o.noise = number(d["noise"], "camera.noise");
  if (d.contains("drop_probability")) o.drop_probability = number(d["drop_probability"], "camera.drop_probability");
  if (d.contains("dropout_start")) o.dropout_start = d["dropout_start"].is_none() ? 1e300 : number(d["dropout_start"], "camera.dropout_start");
  if (d.contains("dropout_end")) o.dropout_end = d["dropout_end"].is_none() ? 1e300 : number(d["dropout_end"], "camera.dropout_end");
}

void parseForce(const py::dict& d, ForceProfileConfig& f) {
  refuseUnknown(d, {"enabled", "start", "end", "force", "times", "forces"}, "VirtualRig config 'force'");
  f.enabled = true;
  if (d.contains("enabled")) f.enabled = d["enabled"].cast<bool>();
  if (d.contains("start")) f.start = number(d["start"], "force.start");
  if (d.contains("end")) f.end = d["end"].is_none() ? 1e300 : number(d["end"], "force.end");
  if (d.contains("force")) f.force = vec2(d["force"], "force.force");
  if (d.contains("times") != d.contains("forces"))
    throw py::value_error("VirtualRig config 'force': 'times' and 'forces' go together");
  if (d.contains("times")) {
    const Array ta = asArray(d["times"], "force.times");
    if (ta.ndim() != 1) throw py::value_error("force.times: expected shape (k,), got " + shapeOf(ta));
    const MatrixXd F = matrixArg(d["forces"], ta.shape(0), 2, "force.forces");
    f.times.assign(ta.data(), ta.data() + ta.shape(0));
    f.forces.clear();
    for (Eigen::Index k = 0; k < F.rows(); ++k) f.forces.emplace_back(F(k, 0), F(k, 1));
  }
}

VirtualRigConfig parseConfig(py::object cfg, py::object seed) {
  VirtualRigConfig c;
  if (!cfg.is_none()) {
    if (!py::isinstance<py::dict>(cfg)) throw py::type_error("VirtualRig config: expected a dict or None");
    const py::dict d = cfg;
    refuseUnknown(d, {"sample_rate", "time_constant", "rate_limit", "p_max", "flex_noise",
                      "flex_quantum", "flex_cutoff", "flex_order", "flex_delay", "pressure_noise",
                      "obstacle", "force", "load_cell", "camera",
                      "base_compliance", "junction_compliance", "seed", "substeps", "integrator"}, "VirtualRig config");
    auto num = [&](const char* k, double& out) { if (d.contains(k)) out = number(d[k], k); };
    num("sample_rate", c.sample_rate);
    num("rate_limit", c.rate_limit);
    num("p_max", c.p_max);
    num("flex_noise", c.flex_noise);
    num("flex_quantum", c.flex_quantum);
    num("flex_cutoff", c.flex_cutoff);
    num("flex_delay", c.flex_delay);
    if (d.contains("flex_order")) {
      const double v = number(d["flex_order"], "flex_order");
      if (v != std::floor(v))
        throw py::value_error("VirtualRig config: flex_order: expected an integer, got " +
                              std::string(py::str(d["flex_order"])));
      c.flex_order = std::abs(v) < 1e6 ? static_cast<int>(v) : -1;  // validate() names it
    }
    num("pressure_noise", c.pressure_noise);
    num("base_compliance", c.base_compliance);
    num("junction_compliance", c.junction_compliance);
    if (d.contains("time_constant")) {
      py::object v = d["time_constant"];
      if (py::isinstance<py::float_>(v) || py::isinstance<py::int_>(v)) {
        c.time_constant = {number(v, "time_constant")};
      } else {
        const Array a = asArray(v, "time_constant");
        if (a.ndim() != 1) throw py::value_error("time_constant: expected a number or shape (n,)");
        c.time_constant.assign(a.data(), a.data() + a.shape(0));
      }
    }
    if (d.contains("seed")) c.seed = d["seed"].cast<std::uint64_t>();
    if (d.contains("substeps")) c.substeps = d["substeps"].cast<int>();
    if (d.contains("integrator")) {
      const std::string m = py::str(d["integrator"]);
      if (m != "rk4" && m != "ros2")
        throw py::value_error("VirtualRig config: integrator: expected 'rk4' or 'ros2', got '" + m + "'");
      c.integrator = m == "rk4" ? Method::Rk4 : Method::Ros2;
    }
    if (d.contains("obstacle") && !d["obstacle"].is_none()) {
      if (!py::isinstance<py::dict>(d["obstacle"])) throw py::type_error("obstacle: expected a dict");
      parseObstacle(d["obstacle"].cast<py::dict>(), c.obstacle);
    }
    if (d.contains("load_cell") && !d["load_cell"].is_none()) {
      if (!py::isinstance<py::dict>(d["load_cell"])) throw py::type_error("load_cell: expected a dict");
      parseLoadCell(d["load_cell"].cast<py::dict>(), c.load_cell);
    }
    if (d.contains("camera") && !d["camera"].is_none()) {
      if (!py::isinstance<py::dict>(d["camera"])) throw py::type_error("camera: expected a dict");
      parseCamera(d["camera"].cast<py::dict>(), c.camera);
    }
    if (d.contains("force") && !d["force"].is_none()) {
      if (!py::isinstance<py::dict>(d["force"])) throw py::type_error("force: expected a dict");
      parseForce(d["force"].cast<py::dict>(), c.force);
    }
  }
  if (!seed.is_none()) c.seed = seed.cast<std::uint64_t>();
  try {
    c.validate();
  } catch (const InvalidRigConfig& e) {
    throw py::value_error(e.what());
  }
  return c;
}

py::dict configDict(const VirtualRigConfig& c) {
  py::dict ob, f, d;
  ob["enabled"] = c.obstacle.enabled;
  ob["point"] = std::vector<double>{c.obstacle.point.x(), c.obstacle.point.y()};
  ob["normal"] = std::vector<double>{c.obstacle.normal.x(), c.obstacle.normal.y()};
  ob["stiffness"] = c.obstacle.stiffness;
  ob["damping"] = c.obstacle.damping;
  f["enabled"] = c.force.enabled;
  f["start"] = c.force.start;
  f["end"] = c.force.end >= 1e300 ? py::object(py::none()) : py::object(py::float_(c.force.end));
  f["force"] = std::vector<double>{c.force.force.x(), c.force.force.y()};
  if (!c.force.times.empty()) {
    f["times"] = c.force.times;
    std::vector<std::vector<double>> F;
    for (const auto& v : c.force.forces) F.push_back({v.x(), v.y()});
    f["forces"] = F;
  }
  d["sample_rate"] = c.sample_rate;
  d["time_constant"] = c.time_constant;
  d["rate_limit"] = c.rate_limit;
  d["p_max"] = c.p_max;
  d["flex_noise"] = c.flex_noise;
  d["flex_quantum"] = c.flex_quantum;
  d["flex_cutoff"] = c.flex_cutoff;
  d["flex_order"] = c.flex_order;
  d["flex_delay"] = c.flex_delay;
  d["pressure_noise"] = c.pressure_noise;
  d["obstacle"] = ob;
  d["force"] = f;
  d["base_compliance"] = c.base_compliance;
  d["junction_compliance"] = c.junction_compliance;
  py::dict lc, cam;
  lc["enabled"] = c.load_cell.enabled;
  lc["point"] = std::vector<double>{c.load_cell.point.x(), c.load_cell.point.y()};
  lc["normal"] = std::vector<double>{c.load_cell.normal.x(), c.load_cell.normal.y()};
  lc["stiffness"] = c.load_cell.stiffness;
  lc["damping"] = c.load_cell.damping;
  lc["noise"] = c.load_cell.noise;
  d["load_cell"] = lc;
  auto when = [](double v) { return v >= 1e300 ? py::object(py::none()) : py::object(py::float_(v)); };
  cam["enabled"] = c.camera.enabled;
  cam["rate"] = c.camera.rate;
  cam["latency"] = c.camera.latency;
  cam["noise"] = c.camera.noise;
  cam["drop_probability"] = c.camera.drop_probability;
  cam["dropout_start"] = when(c.camera.dropout_start);
  cam["dropout_end"] = when(c.camera.dropout_end);
  d["camera"] = cam;
  d["seed"] = c.seed;
  d["substeps"] = c.substeps;
  d["integrator"] = c.integrator == Method::Rk4 ? "rk4" : "ros2";
  return d;
}

// ---- the rig behind Python's VirtualRig: fixed-size fast path for n = 2 ---------------------

// RigHandle lives in rig_handle.hpp so that other layers' bindings (the closed-loop
// simulator in bind_control.cpp) can take a Python VirtualRig.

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
      cam.row(k) = m.tip.x.transpose();
      cam_t[k] = m.tip.t;
      cam_valid[k] = m.tip.valid ? 1 : 0;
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

void bindRig(py::module_& m) {
  py::class_<RigHandle>(m, "VirtualRig", R"doc(
The virtual test rig (docs/virtual_rig.md): a true finger behind valves and sensors.

VirtualRig(finger, config=None, seed=None)

config: dict with any of the keys sample_rate [Hz], time_constant [s] (number or one per
chamber), rate_limit [bar/s], p_max [bar], flex_noise [rad], flex_quantum [rad],
flex_cutoff [Hz] (corner of each section), flex_order (1..4 first-order sections),
flex_delay [s] (pure delay of the flex reading), pressure_noise [bar], base_compliance [rad/(N m)], seed, substeps,
integrator ('ros2' default: L-stable W-method, steps <= 0.5 ms; or 'rk4', the sub-stepped reference),
junction_compliance [rad/(N m)],
load_cell {enabled, point [m], normal, stiffness [N/m], damping [N s/m], noise [N]},
camera {enabled, rate [Hz], latency [s], noise [m], drop_probability, dropout_start [s], dropout_end [s]},
obstacle {enabled, point [m], normal, stiffness [N/m], damping [N s/m]},
force {enabled, start [s], end [s], force [N], times [s], forces [N]}.
Unknown keys raise KeyError naming them; bad values raise ValueError naming the key.
See softgrip._core.default_rig_config() and docs/virtual_rig.md for defaults.
)doc")
      .def(py::init([](const FingerHandle& f, py::object cfg, py::object seed) {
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
           }, py::arg("periods") = 1, "Advance by whole sample periods.")
      .def_property_readonly("measurement", [](const RigHandle& h) {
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
               const TipSample& s = r.measurement().tip;
               return py::make_tuple(s.t, Eigen::Vector2d(s.x), s.valid, s.seq);
             });
           }, "Latest released camera sample (capture time [s], tip [m], valid, seq).")
      .def_property_readonly("substeps", [](const RigHandle& h) { return h.visit([](const auto& r) { return r.substeps(); }); })
      .def_property_readonly("period", [](const RigHandle& h) { return h.visit([](const auto& r) { return r.config().period(); }); })
      .def_property_readonly("config", [](const RigHandle& h) { return h.visit([](const auto& r) { return configDict(r.config()); }); })
      .def("override_flex", [](RigHandle& h, int i, double v) {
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

  m.def("default_rig_config", []() { return configDict(VirtualRigConfig{}); },
        "The virtual rig's default configuration as a dict (documented in docs/virtual_rig.md).");
}

void bindPlant(py::module_& m) {
  bindRig(m);
}

const RegisterBinder reg(10, &bindPlant);

}  // namespace

// The VirtualRig dict parser, shared with the gripper's finger1/finger2 sub-dicts
// (rig_config_dict.hpp).
VirtualRigConfig parseRigConfig(py::object cfg, py::object seed) { return parseConfig(cfg, seed); }
py::dict rigConfigDict(const VirtualRigConfig& c) { return configDict(c); }

}  // namespace softgrip::py_bind
