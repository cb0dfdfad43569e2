// softgrip._core gripper references (locked x_L and shaped x_E curves, the chapter-7
// protocol) and the grasp closed loop (simulate_grasp: a ShapedLockedController on a
// GripperRig, with the object's truth and the drop verdict in the log).
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <memory>

#include "convert.hpp"
#include "gripper_controller_handle.hpp"
#include "record_dict.hpp"
#include "registry.hpp"
#include "softgrip/control/grasp_loop.hpp"
#include "softgrip/control/sequenced_grasp_reference.hpp"
#include "softgrip/plant/gripper_rig.hpp"

namespace softgrip::py_bind {
namespace {

struct GraspReferenceHandle {
  std::shared_ptr<const GraspReferenceGenerator> g;
};

Vec2 plane(py::handle v, const char* name) { return vectorArg(v, 2, name); }

py::dict referenceDict(const GripperReference& r) {
  py::dict d;
  d["xL"] = Vec2(r.xL); d["dxL"] = Vec2(r.dxL); d["ddxL"] = Vec2(r.ddxL);
  d["xE"] = Vec2(r.xE); d["dxE"] = Vec2(r.dxE); d["ddxE"] = Vec2(r.ddxE);
  return d;
}

py::dict runGrasp(GripperRig& rig, GripperControllerHandle& c, const GraspReferenceHandle& r,
                  double duration, py::handle q0, py::handle p0) {
  const Vec<4> q = vectorArg(q0, 4, "q0");
  Vec<4> p = Vec<4>::Zero();
  const bool hold = !p0.is_none();
  if (hold) p = vectorArg(p0, 4, "p0");
  const std::shared_ptr<const GraspReferenceGenerator> ref = onGraspClock(c.get(), r.g);
  GraspLog log;
  {
    py::gil_scoped_release release;  // the run touches no Python object
    log = simulateGrasp(rig, *c.c, *ref, duration, q, hold ? &p : nullptr);  // invalid_argument -> ValueError
  }
  py::dict d = recordDict(toRecord(log), log.controller);
  py::dict outcome;
  outcome["object_enabled"] = log.object_enabled;
  outcome["dropped"] = log.dropped;
  outcome["drop_time"] = log.drop_time;
  d["outcome"] = outcome;
  return d;
}

void bindGraspLoop(py::module_& m) {
  py::class_<GraspReferenceHandle>(m, "GraspReference",
                                   "A gripper reference: locked x_L(t) and shaped x_E(t) [m], gripper frame.")
      .def("at", [](const GraspReferenceHandle& h, double t) { return referenceDict(h.g->at(t)); },
           py::arg("t"), "dict xL, dxL, ddxL, xE, dxE, ddxE at t [s]")
      .def("sample", [](const GraspReferenceHandle& h, py::handle times) {
             const Array a = asArray(times, "t");
             if (a.ndim() != 1) throw py::value_error("t: expected shape (k,), got " + shapeOf(a));
             requireFinite(a.data(), a.size(), "t");
             const Eigen::Map<const Eigen::VectorXd> t(a.data(), a.shape(0));
             Eigen::MatrixXd L(t.size(), 2), E(t.size(), 2);
             GripperReference r;
             for (Eigen::Index k = 0; k < t.size(); ++k) {
               h.g->evaluate(t[k], r);
               L.row(k) = r.xL.transpose();
               E.row(k) = r.xE.transpose();
             }
             return py::make_tuple(L, E);
           }, py::arg("t"), "(x_L (k, 2), x_E (k, 2)) [m] at the times t [s]");
  m.def("sinusoid_grasp_reference",
        [](py::handle centre, py::handle amplitude, py::handle omega, py::handle phase, py::handle shaped) {
          const Vec2 c = plane(centre, "locked_centre"), a = plane(amplitude, "locked_amplitude"),
                     w = plane(omega, "omega"), p = plane(phase, "phase"), e = plane(shaped, "shaped");
          return GraspReferenceHandle{sinusoidGraspReference(c, a, w, p, e)};
        },
        py::arg("locked_centre"), py::arg("locked_amplitude"), py::arg("omega"), py::arg("phase"),
        py::arg("shaped"), "x_L = centre + amplitude sin(omega t + phase) per axis, x_E constant [m].");
  m.def("thesis_grasp_reference", [] { return GraspReferenceHandle{thesisGraspReference()}; },
        "Eqs. 6-64, 6-65: x_E = (20, 0) mm, x_L = (10 + 10 sin 3t, 81 - 17 sin 3t) mm.");
  m.def("simulate_grasp", &runGrasp, py::arg("rig"), py::arg("controller"), py::arg("reference"),
        py::arg("duration"), py::arg("q0"), py::arg("p0") = py::none(),
        "Gripper closed loop from rest at q0 (4,) [rad] (chambers at p0 (4,) [bar] if given, "
        "else vented), the object at rest between the tips; "
        "the run's record as a dict (columns, units, data; outcome: dropped, drop_time, object_enabled).");
}

const RegisterBinder reg(27, &bindGraspLoop);

}  // namespace
}  // namespace softgrip::py_bind
