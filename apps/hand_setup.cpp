#include "hand_setup.hpp"

namespace softgrip::apps {

namespace {
// Finger i's [[hand.finger]] table (i = 1..K-1), or nullptr: finger 1's models.
const HandFingerConfig* ownModels(const RigConfig& c, int i) {
  return i > 0 && !c.hand.finger.empty() ? &c.hand.finger[std::size_t(i - 1)] : nullptr;
}

IdentifiedParams loadFingerFile(const std::string& path, int i, const char* key) {
  try {
    return loadIdentifiedParams(path);
  } catch (const ConfigError& e) {
    throw ConfigError("hand.finger[" + std::to_string(i) + "]." + key + ": " + e.what());
  }
}
}  // namespace

std::unique_ptr<FingerwiseControllerT<2>> makeHandController(const RigConfig& c, const IdentifiedParams* params) {
  std::vector<std::unique_ptr<ControllerT<2>>> fingers;
  for (int i = 0; i < c.hand.fingers; ++i) {
    const HandFingerConfig* own = ownModels(c, i);
    if (own != nullptr && !own->params.empty()) {
      const IdentifiedParams p = loadFingerFile(own->params, i, "params");
      fingers.push_back(makeController(c, c.hand.controller, &p, i));
    } else {
      fingers.push_back(makeController(c, c.hand.controller, params, i));
    }
  }
  return std::make_unique<FingerwiseControllerT<2>>(std::move(fingers));
}

std::shared_ptr<StackedReference> makeHandReference(const RigConfig& c) {
  std::vector<std::shared_ptr<const ReferenceGenerator2>> fingers;
  for (int i = 0; i < c.hand.fingers; ++i)
    fingers.push_back(makeReference(i == 0 || c.hand.references.empty() ? c.reference : c.hand.references[std::size_t(i - 1)]));
  return std::make_shared<StackedReference>(std::move(fingers));
}

HandModelT<2> virtualHandModel(const RigConfig& c) {
  const int K = c.hand.fingers;
  const FingerModelT<2> first = plantFinger(c);
  std::vector<FingerModelT<2>> fingers;
  for (int i = 0; i < K; ++i) {
    const HandFingerConfig* own = ownModels(c, i);
    fingers.push_back(own != nullptr && !own->plant.empty() ? loadFingerFile(own->plant, i, "plant").model : first);
  }
  return HandModelT<2>(std::move(fingers), HandFrame::opposed((K + 1) / 2, K / 2, 0.2));
}

HandRigConfig virtualHandConfig(const RigConfig& c) {
  const VirtualRigConfig v = virtualRigConfig(c);
  HandRigConfig h;
  h.sample_rate = v.sample_rate;
  for (int i = 0; i < c.hand.fingers; ++i) {
    const HandFingerConfig* own = ownModels(c, i);
    VirtualRigConfig f = own != nullptr ? own->virtual_rig : v;
    f.sample_rate = v.sample_rate;
    if (own == nullptr) f.seed = v.seed + std::uint64_t(i);
    f.camera.enabled = false;  // (a hand's run reads no tips)
    f.p_max = std::max(c.loop.segment[2 * i].p_max_bar, c.loop.segment[2 * i + 1].p_max_bar);
    h.finger.push_back(f);
  }
  return h;
}

Vec<Dynamic> virtualHandStart(const RigConfig& c) {
  Vec<Dynamic> q0(2 * c.hand.fingers);
  for (int i = 0; i < c.hand.fingers; ++i) q0.segment<2>(2 * i) = c.virtual_rig.q0;
  return q0;
}

HandRigPlant::HandRigPlant(const RigConfig& c)
    : rig_(virtualHandModel(c), virtualHandConfig(c)), p_(Vec<Dynamic>::Zero(2 * c.hand.fingers)) {
  rig_.reset(virtualHandStart(c));
}

void HandRigPlant::setCommand(const double p_cmd[2]) {
  for (Eigen::Index i = 0; i < p_.size(); ++i) p_[i] = p_cmd[i];
  rig_.setCommand(p_);
}

void HandRigPlant::read(double q[2], double p[2]) const {
  const MeasurementT<Dynamic>& m = rig_.measurement();
  for (Eigen::Index i = 0; i < p_.size(); ++i) q[i] = m.q[i], p[i] = m.p[i];
}

void HandRigPlant::vent() {
  p_.setZero();
  rig_.setCommand(p_);
}

}  // namespace softgrip::apps
