// What softgrip-rig and softgrip-virtual-rig build from a RigConfig: the controller (the
// same ControllerT<2> objects the closed-loop simulator runs), the reference generator, and
// the virtual rig's plant behind the emulated board.
#pragma once

#include <memory>

#include "params_file.hpp"
#include "rig_config.hpp"
#include "softgrip/control/closed_loop.hpp"
#include "softgrip/control/reference.hpp"
#include "softgrip/io/board_emulator.hpp"
#include "softgrip/plant/virtual_rig.hpp"

namespace softgrip::apps {

/// "adaptive" (gains of controller.adaptive.preset, default the finger-scaled "normalised"),
/// "pid" (Table 4.2) or "constant". The controllers' model: the identification result
/// `params` when given (its standard errors scale the normalised adaptation gains), else
/// estimate_scale x thesis finger. p_max of the controller = the smaller segment p_max_bar.
std::unique_ptr<ControllerT<2>> makeController(const RigConfig& c, const std::string& name,
                                               const IdentifiedParams* params = nullptr);
std::unique_ptr<ReferenceGenerator2> makeReference(const ReferenceConfig& r);
/// The virtual rig's settings from the config (thesis finger as truth, [virtual_rig] noise).
VirtualRigConfig virtualRigConfig(const RigConfig& c);
/// The rig's signal path for the closed-loop simulator (what --offline runs): readings
/// through the calibration's ADC counts and back (no velocity: the rig has no such sensor),
/// commands through `supervisor` and the valve's DAC counts, `command_delay` periods late.
ClosedLoopOptionsT<2> rigSignalPath(const io::SegmentCalibration (&seg)[2], CommandSupervisorT<2>& supervisor,
                                    int command_delay = 0);

/// Adapts VirtualRig2 (plant layer) to the board emulator.
class VirtualRigPlant : public io::BoardPlant {
 public:
  VirtualRigPlant(const RigConfig& c);
  void setCommand(const double p_cmd[2]) override { rig_.setCommand(Vec2(p_cmd[0], p_cmd[1])); }
  void advance(double) override { rig_.advance(); }
  void read(double q[2], double p[2]) const override;
  void vent() override { rig_.setCommand(Vec2::Zero()); }
  VirtualRig2& rig() { return rig_; }

 private:
  VirtualRig2 rig_;
};

}  // namespace softgrip::apps
