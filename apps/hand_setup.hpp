// softgrip-rig --hand and softgrip-virtual-rig --hand: a hand of K fingers of two segments
// ([hand], rig_config.hpp) - its controllers, its reference, the virtual hand and the board
// plant that serves it. docs/rig.md, "A hand of K fingers".
#pragma once

#include <memory>
#include <vector>

#include "rig_config.hpp"
#include "rig_setup.hpp"
#include "softgrip/control/fingerwise_controller.hpp"
#include "softgrip/control/stacked_reference.hpp"
#include "softgrip/plant/hand_rig.hpp"

namespace softgrip::apps {

/// hand.controller for every finger (makeController: the same model for each), run as one.
/// @throw ConfigError.
std::unique_ptr<FingerwiseControllerT<2>> makeHandController(const RigConfig& c, const IdentifiedParams* params = nullptr);

/// The hand's reference: finger i's bending-angle reference on segments 2i, 2i + 1, owning them.
class StackedReference final : public ReferenceGeneratorT<Dynamic> {
 public:
  explicit StackedReference(std::vector<std::shared_ptr<const ReferenceGenerator2>> fingers)
      : fingers_(std::move(fingers)), stacked_(pointers(fingers_)) {}
  int n() const override { return stacked_.n(); }
  void evaluate(double t, ReferenceT<Dynamic>& out) const override { stacked_.evaluate(t, out); }

 private:
  static std::vector<const ReferenceGenerator2*> pointers(
      const std::vector<std::shared_ptr<const ReferenceGenerator2>>& owned) {
    std::vector<const ReferenceGenerator2*> out;
    for (const auto& g : owned) out.push_back(g.get());
    return out;
  }
  std::vector<std::shared_ptr<const ReferenceGenerator2>> fingers_;  // (before stacked_, which refers to them)
  StackedReferenceT<2> stacked_;
};

/// Finger 1 on [reference], fingers 2..K on their [[hand.reference]] (or [reference] too).
std::shared_ptr<StackedReference> makeHandReference(const RigConfig& c);

/// The virtual hand: K thesis fingers, each with [virtual_rig]'s settings and its own noise
/// seed (the config's + i), placed two groups opposing (placement does not enter a
/// bending-angle run), at rest at virtual_rig.q0_rad, vented.
HandModelT<2> virtualHandModel(const RigConfig& c);
HandRigConfig virtualHandConfig(const RigConfig& c);
/// virtual_rig.q0_rad for every finger.
Vec<Dynamic> virtualHandStart(const RigConfig& c);

/// Adapts HandRigT<2> (plant layer) to the board emulator: 2K segments on the config's
/// segments 1 .. 2K.
class HandRigPlant : public io::BoardPlant {
 public:
  explicit HandRigPlant(const RigConfig& c);
  int segments() const override { return int(p_.size()); }
  void setCommand(const double p_cmd[2]) override;
  void advance(double) override { rig_.advance(); }
  void read(double q[2], double p[2]) const override;
  void vent() override;

 private:
  HandRigT<2> rig_;
  Vec<Dynamic> p_;
};

}  // namespace softgrip::apps
