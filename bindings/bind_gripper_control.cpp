// softgrip._core two-finger gripper control (chapter 7): the shaped-locked controller, its
// gains (a dict, unknown keys refused, presets "default" and "thesis"), and the gripping
// spring rule. Registers itself after the control layer's bindings.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <functional>
#include <limits>
#include <map>
#include <memory>

#include "convert.hpp"
#include "finger_handle.hpp"
#include "gripper_controller_handle.hpp"
#include "registry.hpp"
#include "settings_dict.hpp"
#include "softgrip/control/controller_factory.hpp"
#include "softgrip/control/controller_settings.hpp"
#include "softgrip/control/gripping_spring.hpp"
#include "softgrip/control/shaped_locked_controller.hpp"

namespace softgrip::py_bind {
namespace {

using Eigen::VectorXd;

ShapedLockedGains presetGains(const std::string& preset) {
  if (const auto g = shapedLockedPreset(preset)) return *g;
  std::string names;
  for (const std::string& n : shapedLockedPresetNames()) names += (names.empty() ? "'" : ", '") + n + "'";
  throw py::value_error("ShapedLockedController preset: expected one of " + names + ", got '" + preset + "'");
}

// The preset ("default" unless given), the gains table's keys over it (controller_settings.hpp).
ShapedLockedGains parseGains(const py::dict& kw) {
  ShapedLockedGains g = presetGains(kw.contains("preset") ? kw["preset"].cast<std::string>() : "default");
  py::dict rest;
  for (auto item : kw)
    if (std::string(py::str(item.first)) != "preset") rest[item.first] = item.second;
  readSettings(rest, shapedLockedSettings(), g, "ShapedLockedController");
  return g;
}

py::dict gainsDict(const ShapedLockedGains& g) { return settingsDict(g, shapedLockedSettings()); }

const FingerModelT<2>& twoSegments(const FingerHandle& f, const char* name) {
  if (!f.model2)
    throw py::value_error(std::string(name) + ": the shaped-locked controller needs a two-segment finger, got n = " +
                          std::to_string(f.n()));
  return *f.model2;
}

Vec2 vec2(py::handle v, const char* name) { return Vec2(vectorArg(v, 2, name)); }

// A camera sample (t_capture, x, y) from Python, or an invalid one for None.
TipSample tipSample(py::handle s, const std::string& name) {
  TipSample out;
  if (s.is_none()) return out;
  Array a = asArray(s, name.c_str());
  if (a.ndim() != 1 || a.shape(0) != 3)
    throw py::value_error(name + ": expected (t_capture, x, y), got shape " + shapeOf(a));
  out.t = a.data()[0];
  out.x = Vec2(a.data()[1], a.data()[2]);
  out.valid = true;
  return out;
}

// The two fingers' camera tips: either the sequence `tips` (one sample or None per finger)
// or the keywords tip (finger 1), tip2 (finger 2); not both.
void readTips(MeasurementT<4>& m, py::handle tip, py::handle tip2, py::handle tips) {
  if (tips.is_none()) {
    m.tips[0] = tipSample(tip, "tip");
    m.tips[1] = tipSample(tip2, "tip2");
    return;
  }
  if (!tip.is_none() || !tip2.is_none())
    throw py::value_error("tips: give the fingers' tips either as tips=[...] or as tip=, tip2=, not both");
  if (!py::isinstance<py::sequence>(tips) || py::isinstance<py::str>(tips))
    throw py::value_error("tips: expected a sequence of (t_capture, x, y) or None, one per finger");
  const py::sequence seq = py::reinterpret_borrow<py::sequence>(tips);
  if (seq.size() > 2)
    throw py::value_error("tips: the gripper has 2 fingers, got " + std::to_string(seq.size()) + " tips");
  for (std::size_t f = 0; f < seq.size(); ++f) m.tips[f] = tipSample(seq[f], "tips[" + std::to_string(f) + "]");
}

// A measurement from Python; NaN allowed in q, p, dq on purpose (the controller must fault).
MeasurementT<4> measurement(double t, py::handle q, py::handle p, py::handle dq) {
  auto vec4 = [](py::handle v, const char* name) -> Vec<4> {
    Array a = asArray(v, name);
    if (a.ndim() != 1 || a.shape(0) != 4)
      throw py::value_error(std::string(name) + ": expected shape (4,), got " + shapeOf(a));
    return Eigen::Map<const Eigen::Vector4d>(a.data());
  };
  MeasurementT<4> m;
  m.t = t;
  m.q = vec4(q, "q");
  m.p = p.is_none() ? Vec<4>(Vec<4>::Zero()) : vec4(p, "p");
  m.has_dq = !dq.is_none();
  m.dq = m.has_dq ? vec4(dq, "dq") : Vec<4>(Vec<4>::Zero());
  return m;
}

void bindPressureLoop(py::module_& m) {
  // The shaped-locked controller's valve-lag compensation alone, for tests against an
  // independent model of the chamber (pressure_loop.hpp).
  using Loop = PressureLoopT<Eigen::Dynamic>;
  py::class_<Loop>(m, "PressureLoop", "Valve-lag compensation of the shaped-locked controller "
                   "(boost through the measured pressure, or lead on the wanted pressure).")
      .def(py::init([](const Eigen::VectorXd& valve_lag, double loop_time, double p_max, bool lead, double rate_limit) {
             return Loop(valve_lag, loop_time, p_max, lead ? PressureLoopMode::Lead : PressureLoopMode::Boost,
                         rate_limit);
           }),
           py::arg("valve_lag"), py::arg("loop_time"), py::arg("p_max"), py::arg("lead") = false,
           py::arg("rate_limit") = std::numeric_limits<double>::infinity())
      .def("start_from", [](Loop& l, const Eigen::VectorXd& p0) { l.startFrom(p0); }, py::arg("p0"),
           "Take over chambers at p0 [bar]: the lead's filter at rest there, the slope limit from p0.")
      .def_property_readonly("enabled", &Loop::enabled)
      .def_property_readonly("reads_pressures", &Loop::readsPressures)
      .def("command", [](Loop& l, double dt, const Eigen::VectorXd& p_d, const Eigen::VectorXd& p_meas) {
             return Eigen::VectorXd(l.command(dt, p_d, p_meas));
           }, py::arg("dt"), py::arg("p_d"), py::arg("p_meas"),
           "The valve command [bar] for the wanted pressures p_d, given the measured ones (boost).");
}

void bindGainsAndSpring(py::module_& m) {
  m.def("shaped_locked_gains", [](const std::string& preset) { return gainsDict(presetGains(preset)); },
        py::arg("preset") = "default",
        "The ShapedLockedGains of a preset as a dict: 'default' (scaled to the thesis finger and "
        "a 1 kHz loop) or 'thesis' (Tables 6.1, 6.2 in SI units).");
  m.def("gripping_spring_stiffness", &grippingSpringStiffness, py::arg("max_object_mass"),
        py::arg("friction_coefficient"), py::arg("grasp_width"), py::arg("safety_factor") = 2.0,
        py::arg("gravity") = 9.81,
        "K_s = s m g / (2 mu w) [N/m]: the squeeze K_s w holds the heaviest object m [kg] by "
        "friction mu on two contacts w [m] apart with safety factor s (eq. 6-63's spring).");
}

void bindShapedLocked(py::module_& m) {
  py::class_<GripperControllerHandle>(m, "ShapedLockedController", R"doc(
Two-finger shaped-and-locked controller (chapter 7). q, p and the command stack both fingers:
(finger 1 segment 1, segment 2, finger 2 segment 1, segment 2); finger 1 sits at +x and is
mirrored (docs/conventions.md). The reference: locked X_L (tips' midpoint) and shaped X_E
(tip 1 - tip 2) in the gripper frame [m] with their rates.)doc")
      .def(py::init([](const FingerHandle& e1, const FingerHandle& e2, double base_separation, py::dict kw) {
             const ShapedLockedGains g = parseGains(kw);
             GripperControllerHandle h;
             GripperFrame frame;
             frame.base_separation = base_separation;
             auto c = makeGripperController("shaped-locked", twoSegments(e1, "estimate1"),
                                            twoSegments(e2, "estimate2"), frame, g);
             h.c.reset(static_cast<ShapedLockedController*>(c.release()));
             return h;
           }),
           py::arg("estimate1"), py::arg("estimate2"), py::arg("base_separation") = 0.2,
           py::arg("gains") = py::dict())
      .def("reset", [](GripperControllerHandle& h, double t, py::handle q, py::handle dq) {
             h.c->reset(measurement(t, q, py::none(), dq));
           }, py::arg("t"), py::arg("q"), py::arg("dq") = py::none())
      .def("step", [](GripperControllerHandle& h, double dt, double t, py::handle q, py::handle xL,
                      py::handle xE, py::handle dxL, py::handle ddxL, py::handle dxE, py::handle ddxE,
                      py::handle p, py::handle dq, py::handle tip, py::handle tip2, py::handle tips) {
             GripperReference r;
             r.xL = vec2(xL, "xL");
             r.xE = vec2(xE, "xE");
             r.dxL = vec2(dxL, "dxL");
             r.ddxL = vec2(ddxL, "ddxL");
             r.dxE = vec2(dxE, "dxE");
             r.ddxE = vec2(ddxE, "ddxE");
             MeasurementT<4> m = measurement(t, q, p, dq);
             readTips(m, tip, tip2, tips);
             return VectorXd(h.c->step(dt, m, r));
           },
           py::arg("dt"), py::arg("t"), py::arg("q"), py::arg("xL"), py::arg("xE"),
           py::arg("dxL") = std::vector<double>{0.0, 0.0}, py::arg("ddxL") = std::vector<double>{0.0, 0.0},
           py::arg("dxE") = std::vector<double>{0.0, 0.0}, py::arg("ddxE") = std::vector<double>{0.0, 0.0},
           py::arg("p") = py::none(), py::arg("dq") = py::none(), py::arg("tip") = py::none(),
           py::arg("tip2") = py::none(), py::arg("tips") = py::none(),
           "One period: chamber pressure commands (4,) [bar]. tips: the fingers' camera samples "
           "(t_capture, x, y) in the gripper frame, one per finger (None: none), read when "
           "use_camera_tips; tip, tip2: the same for finger 1, finger 2 as keywords.")
      .def_property_readonly("name", [](const GripperControllerHandle& h) { return h.get().name(); })
      .def_property_readonly("fault", [](const GripperControllerHandle& h) { return std::string(toString(h.get().fault())); })
      .def_property_readonly("reads", [](const GripperControllerHandle& h) { return signalNames(h.get().reads()); })
      .def_property_readonly("signals", [](const GripperControllerHandle& h) { return signalsDict(h.get().signals()); })
      .def_property_readonly("signal_names", [](const GripperControllerHandle& h) { return h.get().signals().names(); })
      .def_property_readonly("gains", [](const GripperControllerHandle& h) { return gainsDict(h.get().gains()); })
      .def_property_readonly("length_hat", [](const GripperControllerHandle& h) { return VectorXd(h.get().lengthHat()); })
      .def_property_readonly("theta_locked_hat", [](const GripperControllerHandle& h) { return VectorXd(h.get().thetaLockedHat()); })
      .def_property_readonly("theta_shaped_hat", [](const GripperControllerHandle& h) { return VectorXd(h.get().thetaShapedHat()); })
      .def_property_readonly("force_locked_hat", [](const GripperControllerHandle& h) { return Vec2(h.get().forceLockedHat()); })
      .def_property_readonly("force_shaped_hat", [](const GripperControllerHandle& h) { return Vec2(h.get().forceShapedHat()); })
      .def_property_readonly("locked_error", [](const GripperControllerHandle& h) { return Vec2(h.get().lockedError()); })
      .def_property_readonly("shaped_error", [](const GripperControllerHandle& h) { return Vec2(h.get().shapedError()); });
}

void bindGripperControl(py::module_& m) {
  bindPressureLoop(m);
  bindGainsAndSpring(m);
  bindShapedLocked(m);
}

}  // namespace

const RegisterBinder reg_gripper(25, &bindGripperControl);

}  // namespace softgrip::py_bind
