// softgrip._core controllers, reference generators, the ideal rig and the closed-loop
// simulator (control layer). n = 2 runs on the fixed-size fast path; any other n on the
// Dynamic instantiation of the same C++ code.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <memory>
#include <set>
#include <utility>
#include <vector>

#include "convert.hpp"
#include "finger_handle.hpp"
#include "hand_handle.hpp"
#include "registry.hpp"
#include "record_dict.hpp"
#include "rig_handle.hpp"
#include "settings_dict.hpp"
#include "sized.hpp"
#include "softgrip/control/controller_settings.hpp"
#include "softgrip/control.hpp"
#include "softgrip/plant/ideal_rig.hpp"

namespace softgrip::py_bind {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// ---- handles: one object, fixed N = 2 or Dynamic (sized.hpp) ---------------------------------

struct ControllerHandle : Sized<ControllerT> {};
struct PidHandle : ControllerHandle {};
struct PythonControllerHandle : ControllerHandle {};
struct AdaptiveHandle : ControllerHandle {};
struct ReferenceHandle : Sized<ReferenceGeneratorT> {};
/// A hand's fingerwise controller: it steps the fingers' own controller objects, which the
/// Python list it was made from keeps alive.
struct FingerwiseHandle : ControllerHandle {
  py::tuple fingers;
};
struct IdealRigHandle : Sized<IdealRigT> {};

// n entries, or zeros for None. NaN is allowed here on purpose: the controller itself must
// turn it into a fault.
VectorXd signalArg(py::handle v, int n, const char* name) {
  if (v.is_none()) return VectorXd::Zero(n);
  Array a = asArray(v, name);
  if (a.ndim() != 1 || a.shape(0) != n)
    throw py::value_error(std::string(name) + ": expected shape (" + std::to_string(n) + ",), got " + shapeOf(a));
  return Eigen::Map<const VectorXd>(a.data(), n);
}

template <int N>
MeasurementT<N> makeMeasurement(int n, double t, py::handle q, py::handle p, py::handle dq) {
  MeasurementT<N> m;
  m.t = t;
  if (q.is_none()) throw py::value_error("q: expected an array of numbers");  // as asArray says
  m.q = signalArg(q, n, "q");
  m.has_p = !p.is_none();
  m.p = signalArg(p, n, "p");
  m.has_dq = !dq.is_none();
  m.dq = signalArg(dq, n, "dq");
  return m;
}

template <int N>
ReferenceT<N> makeReference(int n, py::handle q, py::handle dq, py::handle ddq) {
  ReferenceT<N> r;
  r.q = signalArg(q, n, "qd");
  r.dq = signalArg(dq, n, "dqd");
  r.ddq = signalArg(ddq, n, "ddqd");
  return r;
}

template <class Fn>
auto translate(Fn&& fn) -> decltype(fn()) {
  try {
    return fn();
  } catch (const std::invalid_argument& e) {
    throw py::value_error(e.what());
  }
}

// The object of a finger's handle (a controller, an ideal rig): Built<2> on the fixed-size
// model for a two-segment finger, Built<Dynamic> otherwise.
template <template <int> class Built, class Handle, class Arg>
Handle makeForFinger(const FingerHandle& f, const Arg& arg) {
  Handle h;
  translate([&] { h.build(f.isTwo(), f.n(), [&](auto N) { return std::make_unique<Built<N>>(f.at<N>(), arg); }); });
  return h;
}

// ---- closed loop -----------------------------------------------------------------------------

py::dict logDict(ClosedLoopLog&& log) { return recordDict(toRecord(log), log.controller); }

// what: "controller: built for" or "reference: has".
void requireRigSize(const char* what, int n, int rig_n) {
  if (n != rig_n)
    throw py::value_error(std::string(what) + " " + std::to_string(n) + " segments, the rig has " + std::to_string(rig_n));
}

// The rig, controller and reference of one run at the same size: a FingerwiseController or a
// stacked reference is dynamic even for two segments, and runs on a hand.
template <class RigH, class... H>
void requireSameSize(const RigH& rig, const H&... h) {
  if (((h.isTwo() != rig.isTwo()) || ...)) throw std::invalid_argument("closed loop: n = 2 mismatch");
}

template <class RigH>
py::dict runClosedLoop(RigH& rig, ControllerHandle& c, const ReferenceHandle& r, double duration,
                       py::object q0, bool log_lyapunov) {
  requireRigSize("controller: built for", c.n, rig.n);
  requireRigSize("reference: has", r.n, rig.n);
  const VectorXd q = q0.is_none() ? VectorXd::Zero(rig.n) : vectorArg(q0, rig.n, "q0");
  ClosedLoopLog log;
  translate([&] {
    py::gil_scoped_release release;
    requireSameSize(rig, c, r);
    rig.visitSized([&](auto& plant, auto N) {
      ClosedLoopOptionsT<N> opt;
      if (const auto* a = dynamic_cast<const AdaptiveSlidingControllerT<N>*>(&c.at<N>()); a && log_lyapunov)
        opt.analysis = lyapunovAnalysis(*a);
      log = simulateClosedLoop<N>(plant, c.at<N>(), r.at<N>(), duration, Vec<N>(q), opt);
    });
    return 0;
  });
  return logDict(std::move(log));
}

// A finger's controller stepped by a hand, owned by its Python handle.
template <int N>
class BorrowedController final : public ControllerT<N> {
 public:
  explicit BorrowedController(ControllerT<N>& c) : c_(c) {}
  void reset(const MeasurementT<N>& m) override { c_.reset(m); }
  const Vec<N>& step(double dt, const MeasurementT<N>& m, const ReferenceT<N>& r) override { return c_.step(dt, m, r); }
  ControllerFault fault() const override { return c_.fault(); }
  std::string name() const override { return c_.name(); }
  const SignalSet& signals() const override { return c_.signals(); }
  int n() const override { return c_.n(); }
  unsigned reads() const override { return c_.reads(); }

 private:
  ControllerT<N>& c_;
};

template <int N>
std::unique_ptr<ControllerT<Dynamic>> fingerwise(const std::vector<ControllerHandle*>& fingers) {
  std::vector<std::unique_ptr<ControllerT<N>>> borrowed;
  for (ControllerHandle* h : fingers) borrowed.push_back(std::make_unique<BorrowedController<N>>(h->at<N>()));
  return std::make_unique<FingerwiseControllerT<N>>(std::move(borrowed));
}

FingerwiseHandle makeFingerwise(py::sequence controllers) {
  std::vector<ControllerHandle*> fingers;
  std::set<const ControllerHandle*> seen;
  bool two = true;
  for (py::handle h : controllers) {
    if (!py::isinstance<ControllerHandle>(h) || py::isinstance<FingerwiseHandle>(h))
      throw py::type_error("FingerwiseController: expected one bending-angle controller per finger, got a " +
                           std::string(py::str(py::type::of(h).attr("__name__"))));
    ControllerHandle* c = &h.cast<ControllerHandle&>();
    if (!seen.insert(c).second)
      throw py::value_error("FingerwiseController: finger " + std::to_string(fingers.size() + 1) +
                            " has the same controller object as an earlier finger (each finger needs its own state)");
    two = two && c->isTwo();
    fingers.push_back(c);
  }
  if (fingers.empty()) throw py::value_error("FingerwiseController: no finger controllers");
  FingerwiseHandle h;
  h.fingers = py::tuple(controllers);
  translate([&] {
    h.dyn = bySize(two, [&](auto N) { return fingerwise<N>(fingers); });
    return 0;
  });
  h.n = h.dyn->n();
  return h;
}

py::dict runHandClosedLoop(HandRigHandle& rig, ControllerHandle& c, const ReferenceHandle& r, double duration,
                           py::object q0) {
  const int n = rig.n;
  if (!c.dyn || c.n != n)
    throw py::value_error("controller: a hand of " + std::to_string(rig.fingers) + " fingers x " +
                          std::to_string(rig.segments) + " segments runs a FingerwiseController of " +
                          std::to_string(n) + " segments (softgrip.control.FingerwiseController), got " +
                          std::to_string(c.n) + " segments");
  if (r.n != n) throw py::value_error("reference: has " + std::to_string(r.n) + " segments, the hand " + std::to_string(n));
  const VectorXd q = q0.is_none() ? VectorXd::Zero(n) : vectorArg(q0, n, "q0");
  // A hand's reference is a dynamic one of K n segments; a two-segment one (a hand of one
  // two-segment finger) is seen as dynamic through a stack of one.
  std::unique_ptr<StackedReferenceT<2>> view;
  if (!r.dyn) view = std::make_unique<StackedReferenceT<2>>(*r.two, 1);
  const ReferenceGeneratorT<Dynamic>& ref = r.dyn ? *r.dyn : *view;
  ClosedLoopLog log;
  translate([&] {
    py::gil_scoped_release release;
    rig.visit([&](auto& h) { log = simulateClosedLoop<Dynamic>(h, *c.dyn, ref, duration, q); });
    return 0;
  });
  return logDict(std::move(log));
}

// ---- binders ---------------------------------------------------------------------------------

void bindReferences(py::module_& m) {
  py::class_<ReferenceHandle>(m, "Reference", "A reference generator q_d(t) with analytic derivatives.")
      .def_property_readonly("n", [](const ReferenceHandle& h) { return h.n; })
      .def("at", [](const ReferenceHandle& h, double t) {
             return h.visit([&](const auto& g) {
               const auto r = g.at(t);
               return py::make_tuple(VectorXd(r.q), VectorXd(r.dq), VectorXd(r.ddq));
             });
           }, py::arg("t"), "(q_d [rad], dq_d [rad/s], ddq_d [rad/s^2]) at time t [s].")
      .def("sample", [](const ReferenceHandle& h, py::handle times) {
             Array ta = asArray(times, "t");
             if (ta.ndim() != 1) throw py::value_error("t: expected shape (k,), got " + shapeOf(ta));
             const Eigen::Index K = ta.shape(0);
             MatrixXd q(K, h.n), dq(K, h.n), ddq(K, h.n);
             h.visit([&](const auto& g) {
               auto r = g.make();
               for (Eigen::Index k = 0; k < K; ++k) {
                 g.evaluate(ta.data()[k], r);
                 q.row(k) = r.q.transpose();
                 dq.row(k) = r.dq.transpose();
                 ddq.row(k) = r.ddq.transpose();
               }
               return 0;
             });
             return py::make_tuple(q, dq, ddq);
           }, py::arg("t"), "Arrays (k, n) of q_d, dq_d, ddq_d at the times t (k,).");

  m.def("sinusoid_reference", [](py::handle offset, py::handle amplitude, py::handle omega,
                                 py::handle phase) {
          Array oa = asArray(offset, "offset");
          if (oa.ndim() != 1 || oa.shape(0) < 1)
            throw py::value_error("offset: expected shape (n,), got " + shapeOf(oa));
          const int n = int(oa.shape(0));
          const VectorXd o = vectorArg(offset, n, "offset"), a = vectorArg(amplitude, n, "amplitude"),
                         w = vectorArg(omega, n, "omega"), ph = vectorArg(phase, n, "phase");
          ReferenceHandle h;
          translate([&] { h.emplace<SinusoidReferenceT>(n, o, a, w, ph); });
          return h;
        }, py::arg("offset"), py::arg("amplitude"), py::arg("omega"), py::arg("phase"),
        "q_d = offset + amplitude sin(omega t + phase), per segment [rad, rad, rad/s, rad].");
  m.def("smooth_step_reference", [](py::handle q0, py::handle q1, double t0, double duration) {
          Array qa = asArray(q0, "q0");
          if (qa.ndim() != 1 || qa.shape(0) < 1)
            throw py::value_error("q0: expected shape (n,), got " + shapeOf(qa));
          const int n = int(qa.shape(0));
          const VectorXd a = vectorArg(q0, n, "q0"), b = vectorArg(q1, n, "q1");
          ReferenceHandle h;
          translate([&] { h.emplace<SmoothStepReferenceT>(n, a, b, t0, duration); });
          return h;
        }, py::arg("q0"), py::arg("q1"), py::arg("t0"), py::arg("duration"),
        "Quintic (minimum-jerk) step from q0 to q1 [rad] over [t0, t0 + duration] [s].");
  m.def("stacked_reference", [](const ReferenceHandle& finger, int fingers) {
          if (fingers < 1) throw py::value_error("stacked_reference: fingers must be >= 1, got " + std::to_string(fingers));
          ReferenceHandle h;
          h.n = fingers * finger.n;
          h.dyn = finger.visitSized([&](auto& g, auto N) -> std::unique_ptr<ReferenceGeneratorT<Dynamic>> {
            return std::make_unique<StackedReferenceT<N>>(g, fingers);
          });
          return h;
        },
        py::arg("finger"), py::arg("fingers"), py::keep_alive<0, 1>(),
        "A hand's reference: `fingers` stacked copies of one finger's (finger-major).");
  m.def("spline_reference", [](py::handle t, py::handle q) {
          Array ta = asArray(t, "t");
          if (ta.ndim() != 1) throw py::value_error("t: expected shape (m,), got " + shapeOf(ta));
          Array qa = asArray(q, "q");
          if (qa.ndim() != 2) throw py::value_error("q: expected shape (m, n), got " + shapeOf(qa));
          const MatrixXd Q = matrixArg(q, ta.shape(0), qa.shape(1), "q");
          const VectorXd T = vectorArg(t, ta.shape(0), "t");
          ReferenceHandle h;
          translate([&] { h.emplace<SplineReferenceT>(int(Q.cols()), T, Q); });
          return h;
        }, py::arg("t"), py::arg("q"),
        "Natural cubic spline through samples t (m,) [s], q (m, n) [rad]; holds the end values.");
}

template <int N>
const Vec<N>& stepN(ControllerT<N>& c, int n, double dt, double t, py::handle q, py::handle p,
                    py::handle dq, py::handle qd, py::handle dqd, py::handle ddqd) {
  const MeasurementT<N> m = makeMeasurement<N>(n, t, q, p, dq);
  const ReferenceT<N> r = makeReference<N>(n, qd, dqd, ddqd);
  return c.step(dt, m, r);
}

// fn(the handle's object as the Concrete<N> its constructor built).
template <template <int> class Concrete, class Handle, class Fn>
auto asBuilt(const Handle& h, Fn&& fn) {
  return h.visitSized([&](auto& c, auto N) { return fn(static_cast<const Concrete<N>&>(c)); });
}

// A controller written in Python, behind the C++ interface, so that the closed-loop simulator
// runs it like any other (for prototyping: every step takes the GIL and crosses into Python,
// ~100x slower than a C++ step; the rig runs C++ controllers only). `impl` has
// reset(t, q, p) and step(dt, t, q, p, qd, dqd, ddqd) -> n pressures [bar]; inputs are checked
// as for every controller (a NaN is a fault and zero pressure, and impl is not called).
template <int N>
class PythonControllerT final : public ControllerT<N> {
 public:
  PythonControllerT(py::object impl, int n, std::string name)
      : impl_(std::move(impl)), n_(n), name_(std::move(name)), u_(Vec<N>::Zero(n)) {}
  ~PythonControllerT() override {
    py::gil_scoped_acquire gil;
    impl_ = py::object();
  }
  void reset(const MeasurementT<N>& m) override {
    py::gil_scoped_acquire gil;
    fault_ = ControllerFault::Ok;
    u_.setZero();
    impl_.attr("reset")(m.t, VectorXd(m.q), VectorXd(m.p));
  }
  const Vec<N>& step(double dt, const MeasurementT<N>& m, const ReferenceT<N>& r) override {
    fault_ = checkControllerInputs(dt, m, r);
    if (fault_ != ControllerFault::Ok) {
      u_.setZero();
      return u_;
    }
    py::gil_scoped_acquire gil;
    const py::object out = impl_.attr("step")(dt, m.t, VectorXd(m.q), VectorXd(m.p), VectorXd(r.q),
                                              VectorXd(r.dq), VectorXd(r.ddq));
    u_ = vectorArg(out, n_, (name_ + ".step() result").c_str());
    return u_;
  }
  ControllerFault fault() const override { return fault_; }
  std::string name() const override { return name_; }
  const SignalSet& signals() const override { return signals_; }
  int n() const override { return n_; }

 private:
  py::object impl_;
  int n_;
  std::string name_;
  Vec<N> u_;
  ControllerFault fault_ = ControllerFault::Ok;
  SignalSet signals_;
};

// The controllers' default gains as Python values (a 1-entry vector as a number): defined once,
// in the C++ gain structs (PidGains: Table 4.2; AdaptiveSlidingGains: Table 4.1, the thesis
// preset, plus the force-adaptation gain).
py::object gainValue(const VectorXd& v) {
  if (v.size() == 1) return py::float_(v[0]);
  return py::tuple(py::cast(std::vector<double>(v.data(), v.data() + v.size())));
}
py::dict defaultGains() {
  const PidGains p;
  const AdaptiveSlidingGains a;
  py::dict pid, adaptive, out;
  pid["kp"] = gainValue(p.kp), pid["ki"] = gainValue(p.ki), pid["kd"] = gainValue(p.kd);
  adaptive["Kv"] = gainValue(a.Kv), adaptive["Kp"] = gainValue(a.Kp), adaptive["Ld"] = gainValue(a.Ld);
  adaptive["Lambda"] = gainValue(a.Lambda), adaptive["force_gain"] = gainValue(a.force_gain);
  out["pid"] = pid;
  out["adaptive_thesis"] = adaptive;
  return out;
}

// kw without the keys a binding reads itself (a preset, standard errors): the rest is the
// gains table's (control/controller_settings.hpp).
py::dict without(const py::dict& kw, std::initializer_list<const char*> keys) {
  py::dict out;
  for (auto item : kw) {
    const std::string k = py::str(item.first);
    if (std::find_if(keys.begin(), keys.end(), [&](const char* x) { return k == x; }) == keys.end())
      out[item.first] = item.second;
  }
  return out;
}

// The gains tables by the name the registry gives each controller (ControllerName::gains):
// each as the dict readers take it and as softgrip-rig's TOML spells it.
template <class S>
py::dict bothForms(const settings::Table<S>& t) {
  py::dict d;
  d["dict"] = settingsTable(t);
  d["file"] = settingsTable(settings::asWritten(t));
  return d;
}
py::dict controllerSettings() {
  py::dict out;
  out["pid"] = bothForms(pidSettings());
  out["adaptive"] = bothForms(adaptiveSlidingSettings());
  out["constant"] = bothForms(constantPressureSettings());
  out["cartesian_adaptive"] = bothForms(cartesianAdaptiveSettings());
  out["cartesian_fl"] = bothForms(cartesianFlSettings());
  out["shaped_locked"] = bothForms(shapedLockedSettings());
  for (const ControllerName& c : kControllerNames)
    if (!out.contains(c.gains)) throw std::logic_error(std::string("no gains table '") + c.gains + "'");
  return out;
}

void bindControllerTables(py::module_& m) {
  m.def("controller_names", []() {
          py::list out;
          for (const ControllerName& c : kControllerNames) {
            py::dict d;
            d["name"] = c.name;
            d["alias"] = c.alias;
            d["space"] = c.space == ReferenceSpace::Joint       ? "joint"
                         : c.space == ReferenceSpace::Fingertip ? "fingertip"
                                                                : "gripper";
            d["fingers"] = c.fingers;
            d["gains"] = c.gains;
            out.append(d);
          }
          return out;
        },
        "The control layer's one table of controller names (control/controller_factory.hpp): "
        "[{name (canonical, the controller's .name), alias (softgrip-rig's spelling), space, "
        "fingers (the one K it drives; 0: any), gains (its table in controller_settings())}].");
  m.def("controller_settings", &controllerSettings,
        "The controllers' gains tables (control/controller_settings.hpp) by the registry's gains name: "
        "{name: {'dict': the Python dict's keys, 'file': softgrip-rig's TOML spelling}}.");
  m.def("default_gains", &defaultGains, "The C++ controllers' default gains: {'pid': Table 4.2, 'adaptive_thesis': Table 4.1 + force_gain}.");
}

void bindControllerInterface(py::module_& m) {
  py::class_<ControllerHandle>(m, "Controller", R"doc(
A bending-angle controller: step(dt, q, qd, ...) -> chamber pressure commands [bar].
The same C++ object the rig loop runs; state is reset with reset(q).)doc")
      .def_property_readonly("n", [](const ControllerHandle& h) { return h.n; })
      .def_property_readonly("name", [](const ControllerHandle& h) {
        return h.visit([](const auto& c) { return c.name(); });
      })
      .def("reset", [](ControllerHandle& h, py::handle q, py::handle p, py::handle dq, double t) {
             h.visitSized([&](auto& c, auto N) { c.reset(makeMeasurement<N>(h.n, t, q, p, dq)); });
           }, py::arg("q"), py::arg("p") = py::none(), py::arg("dq") = py::none(),
           py::arg("t") = 0.0, "Forget all state and start from measured angles q [rad].")
      .def("step", [](ControllerHandle& h, double dt, py::handle q, py::handle qd, py::handle dqd,
                      py::handle ddqd, py::handle p, py::handle dq, double t) {
             return h.visitSized([&](auto& c, auto N) {
               return VectorXd(stepN<N>(c, h.n, dt, t, q, p, dq, qd, dqd, ddqd));
             });
           }, py::arg("dt"), py::arg("q"), py::arg("qd"), py::arg("dqd") = py::none(),
           py::arg("ddqd") = py::none(), py::arg("p") = py::none(), py::arg("dq") = py::none(),
           py::arg("t") = 0.0,
           "One period: measured q [rad] (NaN allowed: it becomes a fault and zero pressure), "
           "reference qd, dqd, ddqd (None = 0) -> pressure commands [bar].")
      .def_property_readonly("fault", [](const ControllerHandle& h) {
        return std::string(toString(h.visit([](const auto& c) { return c.fault(); })));
      }, "'ok' or why the last step commanded zero pressure.")
      .def_property_readonly("signal_names", [](const ControllerHandle& h) {
        return h.visit([](const auto& c) { return c.signals().names(); });
      })
      .def_property_readonly("signals", [](const ControllerHandle& h) {
        return h.visit([](const auto& c) { return signalsDict(c.signals()); });
      }, "Internal signals after the last step, {name: value}.");
}

void bindPythonAndFingerwise(py::module_& m) {
  py::class_<PythonControllerHandle, ControllerHandle>(m, "PythonController", R"doc(
A controller written in Python behind the C++ controller interface, for prototyping in the
closed-loop simulator (softgrip.control.PythonController).)doc")
      .def(py::init([](py::object impl, int n, std::string name) {
             for (const char* method : {"reset", "step"})
               if (!py::hasattr(impl, method))
                 throw py::type_error(std::string("PythonController: the controller object needs a ") + method +
                                      "() method (reset(t, q, p), step(dt, t, q, p, qd, dqd, ddqd) -> pressures)");
             if (n < 1) throw py::value_error("n: expected >= 1 segments");
             PythonControllerHandle h;
             h.emplace<PythonControllerT>(n, impl, n, name);
             return h;
           }),
           py::arg("impl"), py::arg("n"), py::arg("name") = "python");

  py::class_<FingerwiseHandle, ControllerHandle>(m, "FingerwiseController", R"doc(
A hand's bending angles, finger by finger: one controller per finger (each its own object),
run as one controller of the hand's K n stacked segments. A fault on any finger zeroes the
whole hand's command. Signals are the fingers' own, prefixed 'f<i>_'.
)doc")
      .def(py::init(&makeFingerwise), py::arg("controllers"))
      .def_property_readonly("fingers", [](const FingerwiseHandle& h) { return h.fingers; });
}

// A preset first (default "thesis": Table 4.1), then the explicit gains on top.
AdaptiveHandle makeAdaptive(const FingerHandle& est, const py::dict& kw) {
  const std::string preset = kw.contains("preset") ? kw["preset"].cast<std::string>() : std::string("thesis");
  VectorXd theta_std;
  if (kw.contains("theta_std") && !kw["theta_std"].is_none()) {
    // NaN is allowed here: it marks an estimate without a standard error.
    Array a = asArray(kw["theta_std"], "theta_std");
    if (a.ndim() != 1 || a.shape(0) != 3 * est.n())
      throw py::value_error("theta_std: expected shape (" + std::to_string(3 * est.n()) + ",), got " + shapeOf(a));
    theta_std = Eigen::Map<const VectorXd>(a.data(), a.shape(0));
  }
  AdaptiveSlidingGains g = translate([&] {
    return bySize(est.isTwo(), [&](auto N) { return adaptiveGainsPreset<N>(preset, est.at<N>(), theta_std); });
  });
  readSettings(without(kw, {"preset", "theta_std"}), adaptiveSlidingSettings(), g, "AdaptiveSlidingController");
  return makeForFinger<AdaptiveSlidingControllerT, AdaptiveHandle>(est, g);
}

void bindPidAndAdaptive(py::module_& m) {
  py::class_<PidHandle, ControllerHandle>(m, "PidController")
      .def(py::init([](py::handle alpha, py::dict kw) {
             Array aa = asArray(alpha, "alpha_hat");
             if (aa.ndim() != 1 || aa.shape(0) < 1)
               throw py::value_error("alpha_hat: expected shape (n,), got " + shapeOf(aa));
             const int n = int(aa.shape(0));
             PidGains g;
             readSettings(kw, pidSettings(), g, "PidController");
             const VectorXd a = vectorArg(alpha, n, "alpha_hat");
             PidHandle h;
             translate([&] { h.emplace<PidControllerT>(n, a, g); });
             return h;
           }),
           py::arg("alpha_hat"), py::arg("gains") = py::dict(),
           "alpha_hat (n,) [N m/bar]; gains: dict of the PidGains table (controller_settings()['pid']).");

  py::class_<AdaptiveHandle, ControllerHandle>(m, "AdaptiveSlidingController")
      .def(py::init(&makeAdaptive),
           py::arg("estimate"), py::arg("gains") = py::dict(),
           "estimate: the controller's Finger (lengths, gravity, alpha known; masses, stiffness, "
           "damping = initial estimate). gains: dict of AdaptiveSlidingGains fields.")
      .def_property_readonly("theta_hat", [](const AdaptiveHandle& h) {
        return asBuilt<AdaptiveSlidingControllerT>(h, [](const auto& a) { return VectorXd(a.thetaHat()); });
      }, "Parameter estimate [masses (kg), stiffness (N m/rad), damping (N m s/rad)].")
      .def_property_readonly("Ld", [](const AdaptiveHandle& h) {
        return asBuilt<AdaptiveSlidingControllerT>(h, [](const auto& a) { return VectorXd(a.Ld()); });
      }, "Per-parameter adaptation gain Ld (order of theta_hat).")
      .def_property_readonly("force_hat", [](const AdaptiveHandle& h) {
        return asBuilt<AdaptiveSlidingControllerT>(h, [](const auto& a) { return Vec2(a.forceHat()); });
      }, "External tip-force estimate F_hat [N], base frame.")
      .def_property_readonly("sliding_variable", [](const AdaptiveHandle& h) {
        return asBuilt<AdaptiveSlidingControllerT>(h, [](const auto& a) { return VectorXd(a.slidingVariable()); });
      }, "s = (dq - dq_d) + Lambda (q - q_d) [rad/s] after the last step.");
}

void bindIdealRig(py::module_& m) {
  py::class_<IdealRigHandle>(m, "IdealRig", R"doc(
The exact model as a perfect plant: no noise, no pneumatic lag, measurement includes dq.
IdealRig(finger, sample_rate=1000, substeps=0, p_max=2, tip_force=(0, 0), integrator="rk4")
integrator: "rk4" (sub-stepped explicit RK4, substeps=0: as stability needs) or "ros2"
(L-stable Rosenbrock, substeps=0: one step per period).)doc")
      .def(py::init([](const FingerHandle& f, double rate, int substeps, double p_max,
                       py::handle force, const std::string& integrator) {
             IdealRigConfig c;
             if (integrator == "ros2") c.integrator = Method::Ros2;
             else if (integrator != "rk4")
               throw py::value_error("integrator: expected 'rk4' or 'ros2', got '" + integrator + "'");
             c.sample_rate = rate;
             c.substeps = substeps;
             c.p_max = p_max;
             c.tip_force = Vec2(vectorArg(force, 2, "tip_force"));
             return makeForFinger<IdealRigT, IdealRigHandle>(f, c);
           }),
           py::arg("finger"), py::arg("sample_rate") = 1000.0, py::arg("substeps") = 0,
           py::arg("p_max") = 2.0, py::arg("tip_force") = std::vector<double>{0.0, 0.0},
           py::arg("integrator") = "rk4")
      .def_property_readonly("n", [](const IdealRigHandle& h) { return h.n; })
      .def_property_readonly("substeps", [](const IdealRigHandle& h) {
        return h.visit([](const auto& r) { return r.substeps(); });
      });

  m.def("simulate_closed_loop",
        [](py::object rig, ControllerHandle& c, const ReferenceHandle& r, double duration,
           py::object q0, bool log_lyapunov) {
          if (py::isinstance<RigHandle>(rig)) {
            return runClosedLoop(rig.cast<RigHandle&>(), c, r, duration, q0, log_lyapunov);
          }
          if (py::isinstance<HandRigHandle>(rig)) {
            if (log_lyapunov) throw py::value_error("log_lyapunov: a hand has no single-finger Lyapunov function");
            return runHandClosedLoop(rig.cast<HandRigHandle&>(), c, r, duration, q0);
          }
          if (py::isinstance<IdealRigHandle>(rig))
            return runClosedLoop(rig.cast<IdealRigHandle&>(), c, r, duration, q0, log_lyapunov);
          throw py::type_error("rig: expected a VirtualRig, an IdealRig or a HandRig");
        },
        py::arg("rig"), py::arg("controller"), py::arg("reference"), py::arg("duration"),
        py::arg("q0") = py::none(), py::arg("log_lyapunov") = false,
        "Closed loop at the rig's sample rate for `duration` [s] from rest at q0 [rad]; "
        "returns the run's record as a dict (columns, units, data (T, C); softgrip.record.Record.from_run).");
}

// ---- fingertip (task-space) control -----------------------------------------------------------

struct TipReferenceHandle {
  std::shared_ptr<const TipReferenceGenerator> g;
};
template <int N>
using TipControllerOf = TipControllerT<N>;
struct TipControllerHandle : Sized<TipControllerOf> {};
struct CartesianAdaptiveHandle : TipControllerHandle {};
struct CartesianFlHandle : TipControllerHandle {};

TipReferenceHandle tipCurve(std::shared_ptr<const ReferenceGeneratorT<2>> curve) {
  return translate([&] { return TipReferenceHandle{std::make_shared<TipCurveReference>(std::move(curve))}; });
}

template <class RigH>
py::dict runTipClosedLoop(RigH& rig, TipControllerHandle& c, const TipReferenceHandle& r, double duration,
                          py::object q0, bool log_lyapunov) {
  requireRigSize("controller: built for", c.n, rig.n);
  const VectorXd q = q0.is_none() ? VectorXd::Zero(rig.n) : vectorArg(q0, rig.n, "q0");
  ClosedLoopLog log;
  translate([&] {
    py::gil_scoped_release release;
    requireSameSize(rig, c);
    rig.visitSized([&](auto& plant, auto N) {
      TipClosedLoopOptionsT<N> opt;
      if (const auto* a = dynamic_cast<const CartesianAdaptiveControllerT<N>*>(&c.at<N>()); a && log_lyapunov)
        opt.analysis = [a](const FingerModelT<N>& tr, const Vec<N>& qq, const Vec<N>& dq, const TipReference& rr,
                           const Vec2& f) { return a->lyapunov(tr, qq, dq, rr, f); };
      log = simulateClosedLoop<N>(plant, c.at<N>(), *r.g, duration, Vec<N>(q), opt);
    });
    return 0;
  });
  return logDict(std::move(log));
}

void bindTipReferences(py::module_& m) {
  py::class_<TipReferenceHandle>(m, "TipReference",
                                 "A fingertip reference x_d(t) [m], finger base frame, with analytic derivatives.")
      .def("at", [](const TipReferenceHandle& h, double t) {
             const TipReference r = h.g->at(t);
             return py::make_tuple(Vec2(r.x), Vec2(r.dx), Vec2(r.ddx));
           }, py::arg("t"), "(x_d [m], dx_d [m/s], ddx_d [m/s^2]) at time t [s].")
      .def("sample", [](const TipReferenceHandle& h, py::handle times) {
             Array ta = asArray(times, "t");
             if (ta.ndim() != 1) throw py::value_error("t: expected shape (k,), got " + shapeOf(ta));
             const Eigen::Index K = ta.shape(0);
             MatrixXd x(K, 2), dx(K, 2), ddx(K, 2);
             TipReference r;
             for (Eigen::Index k = 0; k < K; ++k) {
               h.g->evaluate(ta.data()[k], r);
               x.row(k) = r.x.transpose();
               dx.row(k) = r.dx.transpose();
               ddx.row(k) = r.ddx.transpose();
             }
             return py::make_tuple(x, dx, ddx);
           }, py::arg("t"), "Arrays (k, 2) of x_d, dx_d, ddx_d at the times t (k,).");
  m.def("tip_ellipse_reference", [](py::handle centre, py::handle amplitude, py::handle omega, py::handle phase) {
          const Vec2 c(vectorArg(centre, 2, "centre")), a(vectorArg(amplitude, 2, "amplitude")),
              w(vectorArg(omega, 2, "omega")), p(vectorArg(phase, 2, "phase"));
          return translate([&] { return TipReferenceHandle{ellipseTipReference(c, a, w, p)}; });
        }, py::arg("centre"), py::arg("amplitude"), py::arg("omega"), py::arg("phase"),
        "x_d = centre + amplitude sin(omega t + phase) per axis [m, m, rad/s, rad].");
  m.def("tip_step_reference", [](py::handle x0, py::handle x1, double t0, double duration) {
          const Vec2 a(vectorArg(x0, 2, "x0")), b(vectorArg(x1, 2, "x1"));
          return tipCurve(translate([&] { return std::make_shared<SmoothStepReferenceT<2>>(a, b, t0, duration); }));
        }, py::arg("x0"), py::arg("x1"), py::arg("t0"), py::arg("duration"),
        "x_d from x0 to x1 [m] by a quintic (minimum-jerk) transition over [t0, t0 + duration] [s].");
  m.def("thesis_tip_reference", [] { return TipReferenceHandle{thesisTipReference()}; },
        "The chapter-6 path as printed: x_d = 62 + 33 sin t mm, y_d = 113 + 26.5 sin(t + 1.57) mm.");
  m.def("tip_spline_reference", [](py::handle t, py::handle x) {
          Array ta = asArray(t, "t");
          if (ta.ndim() != 1) throw py::value_error("t: expected shape (m,), got " + shapeOf(ta));
          const MatrixXd X = matrixArg(x, ta.shape(0), 2, "x");
          const VectorXd T = vectorArg(t, ta.shape(0), "t");
          return tipCurve(translate([&] { return std::make_shared<SplineReferenceT<2>>(T, X); }));
        }, py::arg("t"), py::arg("x"),
        "Natural cubic spline through tip samples t (m,) [s], x (m, 2) [m]; holds the end point.");
}

void bindTipControllers(py::module_& m) {
  py::class_<TipControllerHandle>(m, "TipController",
                                  "A fingertip (task-space) controller: it follows a TipReference.")
      .def_property_readonly("n", [](const TipControllerHandle& h) { return h.n; })
      .def_property_readonly("name", [](const TipControllerHandle& h) {
        return h.visit([](const auto& c) { return c.name(); });
      })
      .def_property_readonly("signals", [](const TipControllerHandle& h) {
        return h.visit([](const auto& c) { return signalsDict(c.signals()); });
      });

  using AG = CartesianAdaptiveGains;
  py::class_<CartesianAdaptiveHandle, TipControllerHandle>(m, "CartesianAdaptiveController")
      .def(py::init([](const FingerHandle& est, py::dict kw) {
             const std::string preset = kw.contains("preset") ? kw["preset"].cast<std::string>() : "default";
             if (preset != "default" && preset != "thesis")
               throw py::value_error("CartesianAdaptiveController preset: expected 'default' or 'thesis', got '" + preset + "'");
             AG g = preset == "thesis" ? cartesianThesisGains() : AG();
             readSettings(without(kw, {"preset"}), cartesianAdaptiveSettings(), g, "CartesianAdaptiveController");
             return makeForFinger<CartesianAdaptiveControllerT, CartesianAdaptiveHandle>(est, g);
           }),
           py::arg("estimate"), py::arg("gains") = py::dict(),
           "estimate: the controller's Finger (lengths = L_hat(0), masses/K/D = theta_hat(0), "
           "alpha = alpha_hat(0)). gains: dict of CartesianAdaptiveGains fields, preset "
           "'default' or 'thesis' (Table 5.1).")
      .def_property_readonly("length_hat", [](const CartesianAdaptiveHandle& h) {
        return asBuilt<CartesianAdaptiveControllerT>(h, [](const auto& a) { return VectorXd(a.lengthHat()); });
      }, "Effective segment lengths L_hat [m].");

  using FG = CartesianFlGains;
  py::class_<CartesianFlHandle, TipControllerHandle>(m, "CartesianFlController")
      .def(py::init([](const FingerHandle& nominal, py::dict kw) {
             FG g;
             readSettings(kw, cartesianFlSettings(), g, "CartesianFlController");
             return makeForFinger<CartesianFlControllerT, CartesianFlHandle>(nominal, g);
           }),
           py::arg("nominal"), py::arg("gains") = py::dict(),
           "Task-space computed torque with the nominal model and lengths (nothing adapted).");
}

void bindTipClosedLoop(py::module_& m) {
  m.def("simulate_tip_closed_loop",
        [](py::object rig, TipControllerHandle& c, const TipReferenceHandle& r, double duration,
           py::object q0, bool log_lyapunov) {
          if (py::isinstance<RigHandle>(rig))
            return runTipClosedLoop(rig.cast<RigHandle&>(), c, r, duration, q0, log_lyapunov);
          if (py::isinstance<IdealRigHandle>(rig))
            return runTipClosedLoop(rig.cast<IdealRigHandle&>(), c, r, duration, q0, log_lyapunov);
          throw py::type_error("rig: expected a VirtualRig or an IdealRig");
        },
        py::arg("rig"), py::arg("controller"), py::arg("reference"), py::arg("duration"),
        py::arg("q0") = py::none(), py::arg("log_lyapunov") = false,
        "Fingertip closed loop (a TipController on a TipReference); the log as simulate_closed_loop's.");
}

void bindControl(py::module_& m) {
  bindReferences(m);
  bindControllerTables(m);
  bindControllerInterface(m);
  bindPythonAndFingerwise(m);
  bindPidAndAdaptive(m);
  bindIdealRig(m);
  bindTipReferences(m);
  bindTipControllers(m);
  bindTipClosedLoop(m);
}

}  // namespace

const RegisterBinder reg(20, &bindControl);

}  // namespace softgrip::py_bind
