// softgrip._core.Finger, simulate_open_loop, and identification's whole-log helpers
// (stacked_regressor, simulate_sampled): the model layer seen from Python.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <string>

#include "convert.hpp"
#include "finger_handle.hpp"
#include "registry.hpp"
#include "sized.hpp"
#include "softgrip/model/simulate_sampled.hpp"
#include "softgrip/model/stacked_regressor.hpp"

namespace softgrip::py_bind {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

FingerModel makeModel(py::handle L, py::handle mu, py::handle K, py::handle D, py::handle a,
                      py::handle g) {
  Array la = asArray(L, "lengths");
  if (la.ndim() != 1 || la.shape(0) < 1)
    throw py::value_error("lengths: expected shape (n,) with n >= 1, got " + shapeOf(la));
  const Eigen::Index n = la.shape(0);
  try {
    return FingerModel(vectorArg(L, n, "lengths"), vectorArg(mu, n, "masses"),
                       vectorArg(K, n, "stiffness"), vectorArg(D, n, "damping"),
                       vectorArg(a, n, "alpha"), vectorArg(g, 2, "gravity"));
  } catch (const InvalidParameter& e) {
    throw py::value_error(e.what());
  }
}

// ---- whole-log helpers of identification (model layer) ----------------------------------

void bindWholeLog(py::module_& m) {
  m.def("stacked_regressor",
        [](const FingerHandle& f, py::handle q, py::handle dq, py::handle ddq) {
          const MatrixXd Q = matrixArg(q, -1, f.n(), "q");
          const MatrixXd DQ = matrixArg(dq, Q.rows(), f.n(), "dq");
          const MatrixXd DDQ = matrixArg(ddq, Q.rows(), f.n(), "ddq");
          MatrixXd Y;
          {
            py::gil_scoped_release release;
            Y = bySize(f.isTwo(), [&](auto N) { return stackedRegressor<N>(f.at<N>(), Q, DQ, DDQ); });
          }
          return Y;
        },
        py::arg("finger"), py::arg("q"), py::arg("dq"), py::arg("ddq"),
        "Dynamic regressor Y_d(q, dq, dq, ddq) of every sample stacked: shape (k*n, 3n), rows "
        "k*n + i; columns [masses, K, D] (eqs. 3-21 to 3-24).");

  m.def("simulate_sampled",
        [](const FingerHandle& f, py::handle q0, py::handle dq0, py::handle pressure, double dt,
           int substeps) {
          const VectorXd q = vectorArg(q0, f.n(), "q0"), v = vectorArg(dq0, f.n(), "dq0");
          const MatrixXd P = matrixArg(pressure, -1, f.n(), "pressure");
          if (!(dt > 0.0)) throw py::value_error("dt: expected > 0");
          if (substeps < 1) throw py::value_error("substeps: expected >= 1");
          MatrixXd Qout;
          {
            py::gil_scoped_release release;
            Qout = bySize(f.isTwo(), [&](auto N) { return simulateSampled<N>(f.at<N>(), q, v, P, dt, substeps); });
          }
          return Qout;
        },
        py::arg("finger"), py::arg("q0"), py::arg("dq0"), py::arg("pressure"), py::arg("dt"),
        py::arg("substeps") = 1,
        "Angles q (k, n) at the samples of `pressure` (k, n) [bar], interpolated linearly "
        "between samples; L-stable Rosenbrock (ROS2), so no stiffness sub-steps are needed.");
}

using FH = FingerHandle;
using FingerClass = py::class_<FH>;

void bindEnergy(py::module_& m) {
  py::class_<Energy>(m, "Energy", "Mechanical energy of the finger [J].")
      .def_readonly("kinetic", &Energy::kinetic)
      .def_readonly("gravity", &Energy::gravity, "gravitational potential -sum mu_i g.com_i")
      .def_readonly("elastic", &Energy::elastic)
      .def_property_readonly("total", &Energy::total)
      .def("__repr__", [](const Energy& e) {
        return "Energy(kinetic=" + std::to_string(e.kinetic) + ", gravity=" +
               std::to_string(e.gravity) + ", elastic=" + std::to_string(e.elastic) + ")";
      });
}

FingerClass bindFingerParameters(py::module_& m) {
  FingerClass c(m, "Finger", py::dynamic_attr());
  c.def(py::init([](py::handle L, py::handle mu, py::handle K, py::handle D, py::handle a,
                       py::handle g) { return FH(makeModel(L, mu, K, D, a, g)); }),
           py::arg("lengths"), py::arg("masses"), py::arg("stiffness"), py::arg("damping"),
           py::arg("alpha"), py::arg("gravity") = std::vector<double>{0.0, 9.81})
      .def_property_readonly("n", &FH::n)
      .def_property_readonly("lengths", [](const FH& f) { return VectorXd(f.model.length); })
      .def_property_readonly("masses", [](const FH& f) { return VectorXd(f.model.mass); })
      .def_property_readonly("stiffness", [](const FH& f) { return VectorXd(f.model.stiffness); })
      .def_property_readonly("damping", [](const FH& f) { return VectorXd(f.model.damping); })
      .def_property_readonly("alpha", [](const FH& f) { return VectorXd(f.model.alpha); })
      .def_property_readonly("gravity", [](const FH& f) { return Eigen::Vector2d(f.model.gravity); })
      .def_property_readonly("theta_d", [](const FH& f) { return VectorXd(dynamicParameters(f.model)); },
                             "dynamic parameters [masses, stiffness, damping]");
  return c;
}

void bindFingerKinematics(FingerClass& c) {
  c.def("tip", [](const FH& f, py::handle q) {
             computeKinematics(f.model, f.data, vectorArg(q, f.n(), "q"));
             return Eigen::Vector2d(f.data.tip);
           }, py::arg("q"), "Fingertip position [m] in the base frame at bending angles q [rad].")
      .def("tip_angle", [](const FH& f, py::handle q) {
             return vectorArg(q, f.n(), "q").sum();
           }, py::arg("q"), "Fingertip frame angle [rad], from +y towards +x.")
      .def("segment_ends", [](const FH& f, py::handle q) {
             computeKinematics(f.model, f.data, vectorArg(q, f.n(), "q"));
             MatrixXd P(f.n() + 1, 2);
             P.topRows(f.n()) = f.data.base.transpose();
             P.row(f.n()) = f.data.tip.transpose();
             return P;
           }, py::arg("q"), "Base of each segment and the tip, shape (n+1, 2) [m].")
      .def("segment_frames", [](const FH& f, py::handle q) {
             computeKinematics(f.model, f.data, vectorArg(q, f.n(), "q"));
             MatrixXd F(f.n() + 1, 3);
             for (int i = 0; i < f.n(); ++i)
               F.row(i) << f.data.base(0, i), f.data.base(1, i), f.data.phi_base[i];
             F.row(f.n()) << f.data.tip.x(), f.data.tip.y(), f.data.tip_angle;
             return F;
           }, py::arg("q"),
           "Frame of each segment's base and of the tip as rows (x [m], y [m], angle [rad]), "
           "shape (n+1, 3). A point with coordinates v in frame i is at (x, y) + R(angle) v.")
      .def("centre_line", [](const FH& f, py::handle q, int points) {
             if (points < 2) throw py::value_error("points_per_segment: expected >= 2");
             const VectorXd qq = vectorArg(q, f.n(), "q");
             computeKinematics(f.model, f.data, qq);
             MatrixXd P(f.n() * (points - 1) + 1, 2);
             int r = 0;
             for (int i = 0; i < f.n(); ++i)
               for (int k = (i == 0 ? 0 : 1); k < points; ++k)
                 P.row(r++) = centreLinePoint(f.model, f.data, qq, i, double(k) / (points - 1)).transpose();
             return P;
           }, py::arg("q"), py::arg("points_per_segment") = 21,
           "Points along the centre line, shape (n*(points-1)+1, 2) [m].")
      .def("centres_of_mass", [](const FH& f, py::handle q) {
             computeKinematics(f.model, f.data, vectorArg(q, f.n(), "q"));
             return MatrixXd(f.data.com.transpose());
           }, py::arg("q"), "Centre of mass of each segment, shape (n, 2) [m].")
      .def("jacobian", [](const FH& f, py::handle q) {
             computeKinematics(f.model, f.data, vectorArg(q, f.n(), "q"));
             return MatrixXd(f.data.J_tip);
           }, py::arg("q"), "Tip Jacobian d tip/d q, shape (2, n) [m/rad].")
      .def("jacobian_dot", [](const FH& f, py::handle q, py::handle dq) {
             computeKinematics(f.model, f.data, vectorArg(q, f.n(), "q"));
             computeKinematicsDerivatives(f.model, f.data, vectorArg(dq, f.n(), "dq"));
             return MatrixXd(f.data.dJ_tip);
           }, py::arg("q"), py::arg("dq"), "Time derivative of the tip Jacobian, shape (2, n).")
      .def("com_jacobians", [](const FH& f, py::handle q) {
             computeKinematics(f.model, f.data, vectorArg(q, f.n(), "q"));
             return MatrixXd(f.data.J_com);
           }, py::arg("q"), "Jacobians of the mass points stacked, shape (2n, n).")
      .def("kinematic_regressor", [](const FH& f, py::handle q) {
             return MatrixXd(kinematicRegressor<Dynamic>(vectorArg(q, f.n(), "q")));
           }, py::arg("q"), "Y_k(q), shape (2, n): tip = Y_k(q) @ lengths.");
}

void bindFingerDynamics(FingerClass& c) {
  c.def("mass_matrix", [](const FH& f, py::handle q) {
             const VectorXd qq = vectorArg(q, f.n(), "q");
             computeDynamics(f.model, f.data, qq, VectorXd::Zero(f.n()).eval());
             return MatrixXd(f.data.M);
           }, py::arg("q"), "M(q), shape (n, n) [kg m^2].")
      .def("coriolis", [](const FH& f, py::handle q, py::handle dq) {
             computeDynamics(f.model, f.data, vectorArg(q, f.n(), "q"), vectorArg(dq, f.n(), "dq"));
             return MatrixXd(f.data.C);
           }, py::arg("q"), py::arg("dq"), "C(q, dq), shape (n, n); M' - 2C is skew-symmetric.")
      .def("gravity_torque", [](const FH& f, py::handle q) {
             const VectorXd qq = vectorArg(q, f.n(), "q");
             computeDynamics(f.model, f.data, qq, VectorXd::Zero(f.n()).eval());
             return VectorXd(f.data.G);
           }, py::arg("q"), "G(q), shape (n,) [N m].")
      .def("forward_dynamics", [](const FH& f, py::handle q, py::handle dq, py::handle p,
                                  py::object fext) {
             const Vec2 fe = fext.is_none() ? Vec2::Zero() : Vec2(vectorArg(fext, 2, "f_ext"));
             return VectorXd(forwardDynamics(f.model, f.data, vectorArg(q, f.n(), "q"),
                                             vectorArg(dq, f.n(), "dq"),
                                             vectorArg(p, f.n(), "pressure"), fe));
           }, py::arg("q"), py::arg("dq"), py::arg("pressure"), py::arg("f_ext") = py::none(),
           "ddq [rad/s^2] from eq. (3-19) for pressures [bar] and a tip force [N].")
      .def("inverse_dynamics", [](const FH& f, py::handle q, py::handle dq, py::handle ddq) {
             return inverseDynamics(f.model, f.data, vectorArg(q, f.n(), "q"),
                                    vectorArg(dq, f.n(), "dq"), vectorArg(ddq, f.n(), "ddq"));
           }, py::arg("q"), py::arg("dq"), py::arg("ddq"),
           "M ddq + (C + D) dq + G + K q [N m].")
      .def("regressor", [](const FH& f, py::handle q, py::handle dq, py::handle dqr, py::handle ddqr) {
             return MatrixXd(dynamicRegressor(f.model, f.data, vectorArg(q, f.n(), "q"),
                                              vectorArg(dq, f.n(), "dq"), vectorArg(dqr, f.n(), "dq_r"),
                                              vectorArg(ddqr, f.n(), "ddq_r")));
           }, py::arg("q"), py::arg("dq"), py::arg("dq_r"), py::arg("ddq_r"),
           "Y_d, shape (n, 3n): Y_d @ theta_d = M ddq_r + C dq_r + D dq_r + G + K q.")
      .def("energy", [](const FH& f, py::handle q, py::handle dq) {
             return energy(f.model, f.data, vectorArg(q, f.n(), "q"), vectorArg(dq, f.n(), "dq"));
           }, py::arg("q"), py::arg("dq"))
      .def("fastest_rate", [](const FH& f, py::handle q) {
             return fastestRate(f.model, f.data, vectorArg(q, f.n(), "q"));
           }, py::arg("q"), "Fastest eigen-rate of the linearised finger [1/s] (stiffness of the ODE).");
}

void bindSimulation(py::module_& m) {
  m.def("thesis_parameters", [] {
    // the one definition of the thesis finger (Table 3.2) is FingerModelT::thesis()
    const FingerModelT<Dynamic> t = FingerModelT<Dynamic>::thesis();
    auto list = [](const VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); };
    py::dict d;
    d["lengths"] = list(t.length);
    d["masses"] = list(t.mass);
    d["stiffness"] = list(t.stiffness);
    d["damping"] = list(t.damping);
    d["alpha"] = list(t.alpha);
    d["gravity"] = std::vector<double>{t.gravity.x(), t.gravity.y()};
    return d;
  }, "The thesis finger (Table 3.2), SI units and bar, from the C++ definition.");

  m.def("simulate_open_loop",
        [](const FH& f, py::handle q0, py::handle dq0, py::handle pressure, py::object fext,
           double dt, int substeps, const std::string& method) {
          if (method != "rk4" && method != "ros2")
            throw py::value_error("method: expected 'rk4' or 'ros2', got '" + method + "'");
          const Method mth = method == "rk4" ? Method::Rk4 : Method::Ros2;
          const VectorXd q = vectorArg(q0, f.n(), "q0"), dq = vectorArg(dq0, f.n(), "dq0");
          const MatrixXd P = matrixArg(pressure, -1, f.n(), "pressure");
          const MatrixXd F = fext.is_none() ? MatrixXd() : matrixArg(fext, P.rows(), 2, "f_ext");
          Trajectory tr;
          {
            py::gil_scoped_release release;
            tr = bySize(f.isTwo(), [&](auto N) { return simulateOpenLoop<N>(f.at<N>(), q, dq, P, F, dt, substeps, mth); });
          }
          return py::make_tuple(tr.t, tr.q, tr.dq);
        },
        py::arg("finger"), py::arg("q0"), py::arg("dq0"), py::arg("pressure"),
        py::arg("f_ext") = py::none(), py::arg("dt"), py::arg("substeps") = 0,
        py::arg("method") = "ros2",
        "Trajectory; pressure (k, n) bar held per step; returns (t, q, dq).");
  m.def("rk4_substeps", [](const FH& f, py::handle q, double dt) {
          return rk4Substeps(f.model, vectorArg(q, f.n(), "q"), dt);
        }, py::arg("finger"), py::arg("q"), py::arg("dt"));
}

void bindModel(py::module_& m) {
  bindEnergy(m);
  FingerClass finger = bindFingerParameters(m);
  bindFingerKinematics(finger);
  bindFingerDynamics(finger);
  bindSimulation(m);  // after Finger: the signatures below name the Python type
  bindWholeLog(m);
}

const RegisterBinder reg(0, &bindModel);

}  // namespace
}  // namespace softgrip::py_bind
