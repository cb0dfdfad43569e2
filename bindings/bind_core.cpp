// softgrip._core: the facts of the core layer that Python needs too, from their one C++
// definition (core/lowpass.hpp).
#include "registry.hpp"
#include "softgrip/core/lowpass.hpp"

namespace softgrip::py_bind {
namespace {

namespace py = pybind11;

void bindCore(py::module_& m) {
  m.def("lowpass_coefficient", &lowPassCoefficient, py::arg("cutoff_hz"), py::arg("dt"),
        "Coefficient a of the flex sensor's first-order low-pass y_k = y_{k-1} + a (x_k - y_{k-1}), "
        "exact for a held input: a = 1 - exp(-2 pi cutoff_hz dt); 1 (no filter) for cutoff_hz 0.");
}

const RegisterBinder reg(-10, &bindCore);

}  // namespace
}  // namespace softgrip::py_bind
