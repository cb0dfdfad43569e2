// Conversions shared by the bindings: numpy in, Eigen out, with a ValueError that says which
// argument had which shape or a non-finite value; a controller's signals out as a dict.
#pragma once

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <Eigen/Core>
#include <sstream>
#include <string>

#include "softgrip/core/controller_types.hpp"

namespace softgrip::py_bind {

namespace py = pybind11;
using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

inline std::string shapeOf(const Array& a) {
  std::ostringstream os;
  os << "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) os << (i ? ", " : "") << a.shape(i);
  if (a.ndim() == 1) os << ",";
  os << ")";
  return os.str();
}

inline Array asArray(py::handle obj, const char* name) {
  Array a = Array::ensure(obj);  // null (error cleared) when obj is not numeric
  if (!a) throw py::value_error(std::string(name) + ": expected an array of numbers");
  return a;
}

inline void requireFinite(const double* x, py::ssize_t size, const char* name) {
  for (py::ssize_t i = 0; i < size; ++i)
    if (!std::isfinite(x[i])) {
      std::ostringstream os;
      os << name << ": entry " << i << " is " << x[i] << ", expected finite values";
      throw py::value_error(os.str());
    }
}

/// A vector of exactly n finite entries.
inline Eigen::VectorXd vectorArg(py::handle obj, Eigen::Index n, const char* name) {
  Array a = asArray(obj, name);
  if (a.ndim() != 1 || a.shape(0) != n) {
    std::ostringstream os;
    os << name << ": expected shape (" << n << ",), got " << shapeOf(a);
    throw py::value_error(os.str());
  }
  requireFinite(a.data(), a.size(), name);
  return Eigen::Map<const Eigen::VectorXd>(a.data(), n);
}

/// A rows x cols matrix of finite entries (rows < 0: any number of rows).
inline Eigen::MatrixXd matrixArg(py::handle obj, Eigen::Index rows, Eigen::Index cols,
                                 const char* name) {
  Array a = asArray(obj, name);
  if (a.ndim() != 2 || (rows >= 0 && a.shape(0) != rows) || a.shape(1) != cols) {
    std::ostringstream os;
    os << name << ": expected shape (" << (rows >= 0 ? std::to_string(rows) : "k") << ", "
       << cols << "), got " << shapeOf(a);
    throw py::value_error(os.str());
  }
  requireFinite(a.data(), a.size(), name);
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  return Eigen::Map<const RowMajor>(a.data(), a.shape(0), cols);
}

/// A controller's named signals as {name: value} (for its `signals` property).
inline py::dict signalsDict(const SignalSet& s) {
  py::dict d;
  for (int i = 0; i < s.size(); ++i) d[py::str(s.names()[std::size_t(i)])] = s[i];
  return d;
}

}  // namespace softgrip::py_bind
