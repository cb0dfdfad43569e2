// softgrip._core.GripperRig (plant layer): the two-finger gripper holding an object
// (docs/virtual_rig.md, "Two-finger gripper"), configured from a dict whose keys mirror
// GripperRigConfig's settings table; finger1/finger2 are VirtualRig config dicts.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <memory>
#include <string>

#include "convert.hpp"
#include "finger_handle.hpp"
#include "registry.hpp"
#include "settings_dict.hpp"
#include "softgrip/plant/gripper_rig.hpp"

namespace softgrip::py_bind {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// The config dict <-> GripperRigConfig, both from its settings table (plant/gripper_rig.hpp):
// finger1/finger2 are VirtualRig dicts, object and contact the grasped object's.
GripperRigConfig parseGripperConfig(py::object cfg) {
  GripperRigConfig c;
  if (!cfg.is_none()) readSettings(cfg, gripperRigSettings(), c, "GripperRig config");
  return c;
}

py::dict gripperConfigDict(const GripperRigConfig& c) { return settingsDict(c, gripperRigSettings()); }

const FingerModel2& model2(const FingerHandle& f, const char* name) {
  if (!f.model2) throw py::value_error(std::string(name) + ": the gripper needs two-segment fingers, got n = " + std::to_string(f.n()));
  return *f.model2;
}

int fingerIndex(int i) {
  if (i != 0 && i != 1) throw py::index_error("finger: expected 0 (finger 1) or 1 (finger 2)");
  return i;
}

py::dict contactDict(const ContactState& s) {
  py::dict d;
  d["in_contact"] = s.in_contact;
  d["normal_force"] = s.normal_force;
  d["tangential_force"] = s.tangential_force;
  d["sliding"] = s.sliding;
  d["slip_distance"] = s.slip_distance;
  d["slip_speed"] = s.slip_speed;
  d["point"] = Eigen::Vector2d(s.point);
  d["normal"] = Eigen::Vector2d(s.normal);
  d["depth"] = s.depth;
  return d;
}

py::tuple sampleTuple(const TipSample& s) { return py::make_tuple(s.t, Eigen::Vector2d(s.x), s.valid, s.seq); }

Vec3 vec3(py::handle v, const char* name) { return Vec3(vectorArg(v, 3, name)); }
Vec<4> vec4(py::handle v, const char* name) { return Vec<4>(vectorArg(v, 4, name)); }

// Row k: the reading and truth at t_k, then command row k is sent and one period runs.
py::dict runGripper(GripperRig& g, const MatrixXd& P) {
  const Eigen::Index K = P.rows();
  VectorXd t(K);
  MatrixXd q(K, 4), p(K, 4), qt(K, 4), pose(K, 3), tip1(K, 2), tip2(K, 2), fn(K, 2), ft(K, 2);
  Eigen::VectorXi dropped(K);
  {
    py::gil_scoped_release release;
    for (Eigen::Index k = 0; k < K; ++k) {
      const MeasurementT<4>& m = g.measurement();
      t[k] = m.t;
      q.row(k) = m.q.transpose();
      p.row(k) = m.p.transpose();
      qt.row(k) = g.q().transpose();
      pose.row(k) = g.objectPose().transpose();
      tip1.row(k) = g.tip(0).transpose();
      tip2.row(k) = g.tip(1).transpose();
      for (int i = 0; i < 2; ++i) {
        const ContactState c = g.contact(i);
        fn(k, i) = c.normal_force;
        ft(k, i) = c.tangential_force;
      }
      dropped[k] = g.dropped() ? 1 : 0;
      g.setCommand(P.row(k).transpose());
      g.advance();
    }
  }
  py::dict out;
  out["t"] = t;
  out["p_cmd"] = P;
  out["q"] = q;
  out["p"] = p;
  out["q_true"] = qt;
  out["object_pose"] = pose;
  out["tip1"] = tip1;
  out["tip2"] = tip2;
  out["normal_force"] = fn;
  out["tangential_force"] = ft;
  out["dropped"] = dropped;
  return out;
}

void bindGripper(py::module_& m) {
  m.def("gripper_settings", []() { return settingsTable(gripperRigSettings()); },
        "The gripper's settings table, as softgrip._core.rig_settings() (plant/gripper_rig.hpp).");
  py::class_<GripperRig>(m, "GripperRig", R"doc(
The two-finger gripper holding a square object (docs/virtual_rig.md, "Two-finger gripper").

GripperRig(finger1, finger2, config=None): two 2-segment Fingers (finger 1 at +x, mirrored).
config keys: finger1, finger2 (VirtualRig config dicts), base_separation [m],
object_enabled, object {side [m], mass [kg], inertia [kg m^2] (None/0: m a^2/6),
gravity [m/s^2]}, contact {stiffness [N/m], damping [N s/m], friction, tangential_stiffness
[N/m], tangential_damping [N s/m], tip_radius [m]}. Unknown keys raise KeyError naming them;
bad values ValueError naming the key. Every key: softgrip._core.gripper_settings() (the
table docs/virtual_rig.md lists). Gripper frame: origin between the bases, y down.
)doc")
      .def(py::init([](const FingerHandle& f1, const FingerHandle& f2, py::object cfg) {
             const GripperRigConfig c = parseGripperConfig(cfg);
             try {
               return std::make_unique<GripperRig>(model2(f1, "finger1"), model2(f2, "finger2"), c);
             } catch (const InvalidRigConfig& e) {
               throw py::value_error(e.what());
             }
           }),
           py::arg("finger1"), py::arg("finger2"), py::arg("config") = py::none())
      .def("reset", [](GripperRig& g, py::handle q0, py::object pose, py::object p0) {
             const Vec<4> q = vec4(q0, "q0");
             if (pose.is_none() && p0.is_none()) return g.reset(q);
             if (pose.is_none()) {
               g.reset(q);
               return g.reset(q, g.objectPose(), vec4(p0, "p0"));
             }
             g.reset(q, vec3(pose, "pose"), p0.is_none() ? Vec<4>::Zero().eval() : vec4(p0, "p0"));
           }, py::arg("q0"), py::arg("pose") = py::none(), py::arg("p0") = py::none(),
           "Fingers at rest at q0 (4,) [rad]; the object at rest between the tips (or at pose (x, y, angle));\n"
           "chambers vented, or at p0 (4,) [bar] with the valves holding it.")
      .def("set_command", [](GripperRig& g, py::handle p) { g.setCommand(vec4(p, "p_cmd")); }, py::arg("p_cmd"),
           "Valve commands (finger 1 seg 1, seg 2, finger 2 seg 1, seg 2) [bar].")
      .def("advance", [](GripperRig& g, int periods) {
             if (periods < 0) throw py::value_error("periods: expected >= 0");
             for (int k = 0; k < periods; ++k) g.advance();
           }, py::arg("periods") = 1)
      .def_property_readonly("measurement", [](const GripperRig& g) {
             const auto& m = g.measurement();
             return py::make_tuple(m.t, VectorXd(m.q), VectorXd(m.p));
           }, "Latest reading (t [s], q (4,) [rad], p (4,) [bar]).")
      .def_property_readonly("camera_samples", [](const GripperRig& g) {
             return py::make_tuple(sampleTuple(g.measurement().tips[0]), sampleTuple(g.measurement().tips[1]));
           }, "Both cameras' latest samples, gripper frame: ((t, tip, valid, seq), (...)).")
      .def_property_readonly("provides", &GripperRig::provides)
      .def_property_readonly("time", &GripperRig::time)
      .def_property_readonly("q", [](const GripperRig& g) { return VectorXd(g.q()); })
      .def_property_readonly("dq", [](const GripperRig& g) { return VectorXd(g.dq()); })
      .def_property_readonly("chamber_pressure", [](const GripperRig& g) { return VectorXd(g.chamberPressure()); })
      .def_property_readonly("command", [](const GripperRig& g) { return VectorXd(g.command()); })
      .def("tip", [](const GripperRig& g, int i) { return Eigen::Vector2d(g.tip(fingerIndex(i))); }, py::arg("finger"),
           "True tip of finger 0 or 1 [m], gripper frame.")
      .def("finger_model", [](const GripperRig& g, int i) {
             return FingerHandle(g.finger(fingerIndex(i)).truth().template cast<Dynamic>());
           }, py::arg("finger"), "The true model of finger 0 or 1 (a Finger).")
      .def_property_readonly("object_pose", [](const GripperRig& g) { return Eigen::Vector3d(g.objectPose()); })
      .def_property_readonly("object_velocity", [](const GripperRig& g) { return Eigen::Vector3d(g.objectVelocity()); })
      .def("contact", [](const GripperRig& g, int i) { return contactDict(g.contact(fingerIndex(i))); }, py::arg("finger"))
      .def_property_readonly("dropped", &GripperRig::dropped)
      .def_property_readonly("drop_time", &GripperRig::dropTime, "[s]; < 0 if not dropped")
      .def_property_readonly("substeps", &GripperRig::substeps)
      .def_property_readonly("period", [](const GripperRig& g) { return g.config().finger[0].period(); })
      .def_property_readonly("config", [](const GripperRig& g) { return gripperConfigDict(g.config()); })
      .def("run", [](GripperRig& g, py::handle p_cmd) { return runGripper(g, matrixArg(p_cmd, -1, 4, "p_cmd")); },
           py::arg("p_cmd"), R"doc(
Open-loop run from the current state: p_cmd (k, 4) [bar], row j sent at the j-th period.
Returns arrays, row j at t_j: t, p_cmd, q, p (measured), q_true (k, 4), object_pose (k, 3),
tip1, tip2 (k, 2), normal_force, tangential_force (k, 2), dropped (k,).)doc");
}

const RegisterBinder reg(12, &bindGripper);

}  // namespace
}  // namespace softgrip::py_bind
