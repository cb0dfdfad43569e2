// softgrip._core.HandRig (plant layer): a hand of K fingers placed by their base poses
// (docs/virtual_rig.md, "A hand of K fingers"); each finger's config is a VirtualRig config dict
// (its settings table's reader; the hand validates every finger and names it).
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "convert.hpp"
#include "finger_handle.hpp"
#include "hand_handle.hpp"
#include "registry.hpp"
#include "sized.hpp"
#include "settings_dict.hpp"
#include "softgrip/plant/virtual_rig_config.hpp"

namespace softgrip::py_bind {
namespace {

using Eigen::VectorXd;

// (x, y, angle, mirrored) -> a placement; the error names the finger.
FingerPlacement placementArg(py::handle p, int i) {
  const std::string where = "placements[" + std::to_string(i) + "]";
  py::sequence s;
  try {
    s = p.cast<py::sequence>();
  } catch (const py::cast_error&) {
    throw py::value_error(where + ": expected (x, y, angle, mirrored)");
  }
  if (py::len(s) != 4) throw py::value_error(where + ": expected (x, y, angle, mirrored), got " + std::to_string(py::len(s)) + " values");
  if (!py::isinstance<py::bool_>(s[3])) throw py::value_error(where + ": mirrored must be True or False");
  return {Vec2(s[0].cast<double>(), s[1].cast<double>()), s[2].cast<double>(), s[3].cast<bool>()};
}

py::list placementList(const HandFrame& f) {
  py::list out;
  for (int i = 0; i < f.fingers(); ++i) {
    const FingerPlacement& p = f.placement(i);
    out.append(py::make_tuple(p.base.x(), p.base.y(), p.angle, p.mirrored));
  }
  return out;
}

HandFrame frameArg(py::object placements, int fingers) {
  if (placements.is_none()) {
    if (fingers == 1) return HandFrame::single();
    if (fingers == 2) return HandFrame::gripper(0.2);
    throw py::value_error("HandRig: a hand of " + std::to_string(fingers) +
                          " fingers needs its placements (softgrip.hand.opposed(...) or (x, y, angle, mirrored) per finger)");
  }
  std::vector<FingerPlacement> p;
  int i = 0;
  for (py::handle h : placements) p.push_back(placementArg(h, i++));
  if (int(p.size()) != fingers)
    throw py::value_error("HandRig: " + std::to_string(p.size()) + " placements for " + std::to_string(fingers) + " fingers");
  try {
    return HandFrame(std::move(p));
  } catch (const std::invalid_argument& e) {
    throw py::value_error(e.what());
  }
}

HandRigConfig configArg(py::object configs, int fingers, double sample_rate) {
  HandRigConfig c;
  c.sample_rate = sample_rate;
  if (configs.is_none()) return c;
  int i = 0;
  for (py::handle h : configs) {
    py::object cfg = py::reinterpret_borrow<py::object>(h);
    // A finger without its own seed gets i + 1, so that the fingers' noise differs.
    const bool seeded = py::isinstance<py::dict>(cfg) && cfg.cast<py::dict>().contains("seed");
    VirtualRigConfig f;
    try {
      if (!cfg.is_none()) readSettings(cfg, virtualRigSettings(), f, "VirtualRig config");
      if (!seeded) f.seed = std::uint64_t(i + 1);
    } catch (const py::key_error& e) {  // name the finger: "configs[2]: VirtualRig config: ..."
      throw py::key_error("configs[" + std::to_string(i) + "]: " + e.what());
    } catch (const py::value_error& e) {
      throw py::value_error("configs[" + std::to_string(i) + "]: " + e.what());
    } catch (const std::invalid_argument& e) {
      throw py::value_error("configs[" + std::to_string(i) + "]: " + e.what());
    }
    if (!(py::isinstance<py::dict>(cfg) && cfg.cast<py::dict>().contains("sample_rate"))) f.sample_rate = sample_rate;
    c.finger.push_back(f);
    ++i;
  }
  if (i != fingers)
    throw py::value_error("HandRig: " + std::to_string(i) + " configs for " + std::to_string(fingers) + " fingers");
  return c;
}

template <int N>
HandModelT<N> handModel(const std::vector<const FingerHandle*>& f, HandFrame frame) {
  std::vector<FingerModelT<N>> m;
  for (const FingerHandle* h : f) m.push_back(h->at<N>());
  return HandModelT<N>(std::move(m), std::move(frame));
}

HandRigHandle makeHand(py::list fingers, py::object placements, py::object configs, double sample_rate) {
  std::vector<const FingerHandle*> f;
  for (py::handle h : fingers) {
    f.push_back(&h.cast<const FingerHandle&>());
  }
  if (f.empty()) throw py::value_error("HandRig: no fingers");
  HandRigHandle h;
  h.fingers = int(f.size());
  h.segments = f[0]->n();
  HandFrame frame = frameArg(placements, h.fingers);
  const HandRigConfig cfg = configArg(configs, h.fingers, sample_rate);
  bool two = true;
  for (const FingerHandle* x : f) two = two && x->isTwo();
  try {
    h.build(two, h.fingers * h.segments,
            [&](auto N) { return std::make_unique<HandRigT<N>>(handModel<N>(f, std::move(frame)), cfg); });
  } catch (const std::invalid_argument& e) {
    throw py::value_error(e.what());
  }
  return h;
}

void bindHand(py::module_& m) {
  m.def("hand_opposed", [](int first, int second, double separation) {
          try {
            return placementList(HandFrame::opposed(first, second, separation));
          } catch (const std::invalid_argument& e) {
            throw py::value_error(e.what());
          }
        },
        py::arg("first"), py::arg("second"), py::arg("separation"),
        "Placements (x, y, angle, mirrored) of `first` fingers at +separation/2 bending towards -x "
        "and `second` at -separation/2 bending towards +x (stacked in depth).");
  py::class_<HandRigHandle>(m, "HandRig", R"doc(
A hand of K fingers, each its own virtual rig, sampled together. Stacked vectors are
finger-major (finger 1 segment 1..n, finger 2 ...); tips (x1, y1, x2, y2, ...) in the hand frame.
)doc")
      .def(py::init(&makeHand), py::arg("fingers"), py::arg("placements") = py::none(),
           py::arg("configs") = py::none(), py::arg("sample_rate") = 1000.0,
           "fingers: list of Finger (same segment count); placements: (x, y, angle, mirrored) per "
           "finger [m, rad] (default: one finger at the origin, or the thesis gripper for two); "
           "configs: one VirtualRig config dict per finger (a finger without a seed gets seed i + 1).")
      .def_property_readonly("fingers", [](const HandRigHandle& h) { return h.fingers; })
      .def_property_readonly("segments", [](const HandRigHandle& h) { return h.segments; })
      .def_property_readonly("n", [](const HandRigHandle& h) { return h.n; })
      .def_property_readonly("placements", [](const HandRigHandle& h) {
        return h.visit([](const auto& r) { return placementList(r.truth().frame()); });
      })
      .def_property_readonly("sample_rate", [](const HandRigHandle& h) {
        return h.visit([](const auto& r) { return r.config().sample_rate; });
      })
      .def("channel_names", [](const HandRigHandle& h) {
        return h.visit([](const auto& r) {
          std::vector<std::string> out;
          for (int i = 0; i < r.truth().n(); ++i) out.push_back(r.truth().channelName(i));
          return out;
        });
      }, "Names of the stacked entries: 'f1s1', 'f1s2', 'f2s1', ...")
      .def("reset", [](HandRigHandle& h, py::handle q0) {
        const VectorXd q = vectorArg(q0, h.n, "q0");
        h.visit([&](auto& r) { r.reset(q); });
      }, py::arg("q0"))
      .def("set_command", [](HandRigHandle& h, py::handle p) {
        const VectorXd v = vectorArg(p, h.n, "p");
        h.visit([&](auto& r) { r.setCommand(v); });
      }, py::arg("p"))
      .def("advance", [](HandRigHandle& h) { h.visit([](auto& r) { r.advance(); }); })
      .def_property_readonly("time", [](const HandRigHandle& h) { return h.visit([](const auto& r) { return r.time(); }); })
      .def_property_readonly("q", [](const HandRigHandle& h) { return h.visit([](const auto& r) { return VectorXd(r.q()); }); })
      .def_property_readonly("tip", [](const HandRigHandle& h) { return h.visit([](const auto& r) { return VectorXd(r.tip()); }); })
      .def_property_readonly("q_meas", [](const HandRigHandle& h) {
        return h.visit([](const auto& r) { return VectorXd(r.measurement().q); });
      });
}

const RegisterBinder reg(13, &bindHand);

}  // namespace
}  // namespace softgrip::py_bind
