// What softgrip-rig and softgrip-virtual-rig build from a RigConfig: the controller (the
// same ControllerT<2> objects the closed-loop simulator runs), the reference generator, and
// the virtual rig's plant behind the emulated board.
#pragma once

#include <memory>
#include <vector>

#include "params_file.hpp"
#include "rig_config.hpp"
#include "softgrip/control/closed_loop.hpp"
#include "softgrip/control/reference.hpp"
#include "softgrip/control/tip_reference.hpp"
#include "softgrip/io/board_emulator.hpp"
#include "softgrip/plant/virtual_rig.hpp"

namespace softgrip::apps {

/// "adaptive" (gains of controller.adaptive.preset, default the finger-scaled "normalised"),
/// "pid" (Table 4.2) or "constant". The controllers' model: the identification result
/// `params` when given (its standard errors scale the normalised adaptation gains), else
/// estimate_scale x thesis finger. p_max of the controller = the smaller p_max_bar of the
/// finger's segments (finger i: loop.segment[2i], [2i + 1]).
std::unique_ptr<ControllerT<2>> makeController(const RigConfig& c, const std::string& name,
                                               const IdentifiedParams* params = nullptr, int finger = 0);
/// "cartesian-adaptive" ([controller.cartesian_adaptive] over CartesianAdaptiveGains(), p_max
/// and the slope limit of the rig) or "cartesian-fl" ([controller.cartesian_fl]), on the same
/// model as makeController. @throw ConfigError.
std::unique_ptr<TipControllerT<2>> makeTipController(const RigConfig& c, const std::string& name,
                                                     const IdentifiedParams* params = nullptr);
std::unique_ptr<ReferenceGenerator2> makeReference(const ReferenceConfig& r);
/// The fingertip reference named by tip.reference / --reference (rig_config.hpp). @throw ConfigError.
std::shared_ptr<TipReferenceGenerator> makeTipReference(const std::string& spec);
/// The virtual rig's settings from the config ([virtual_rig] noise, the loop's rate and p_max).
VirtualRigConfig virtualRigConfig(const RigConfig& c);
/// The plant's model of a finger, or a hand's finger 1: virtual_rig.finger's parameter file,
/// else the thesis finger. @throw ConfigError naming virtual_rig.finger and what is wrong with the file.
FingerModelT<2> plantFinger(const RigConfig& c);
/// The gripper's fingers are the thesis finger: a virtual_rig.finger is refused for them
/// (`mode`: "--gripper") rather than left unused. @throw ConfigError.
void requireThesisPlant(const RigConfig& c, const char* mode);
/// The rig's signal path for the closed-loop simulator (what --offline runs): readings
/// through the calibration's ADC counts and back (no velocity: the rig has no such sensor),
/// commands through `supervisor` and the valve's DAC counts, `command_delay` periods late.
/// `seg`: the run's n segments (a finger's two, a hand's K n), in the controller's order.
template <int N, class Reference = JointReferenceT<N>>
ClosedLoopOptionsT<N, Reference> rigSignalPathOf(const io::SegmentCalibration* seg, int n,
                                                 CommandSupervisorT<N>& supervisor, int command_delay = 0) {
  ClosedLoopOptionsT<N, Reference> path;
  path.supervisor = &supervisor;
  const std::vector<io::SegmentCalibration> s(seg, seg + n);
  path.sense = [s](MeasurementT<N>& m) {
    for (std::size_t i = 0; i < s.size(); ++i) {
      m.q[Eigen::Index(i)] = s[i].flex.toUnits(s[i].flex.toCounts(m.q[Eigen::Index(i)]));
      m.p[Eigen::Index(i)] = s[i].pressure.toUnits(s[i].pressure.toCounts(m.p[Eigen::Index(i)]));
    }
    m.has_dq = false;
  };
  path.actuate = [s](Vec<N>& u) {
    for (std::size_t i = 0; i < s.size(); ++i) u[Eigen::Index(i)] = s[i].valve.toBar(s[i].valve.toCounts(u[Eigen::Index(i)]));
  };
  path.command_delay = command_delay;
  return path;
}
/// One finger's: the first two of the rig config's segments.
template <class Reference = JointReferenceT<2>>
ClosedLoopOptionsT<2, Reference> rigSignalPath(const io::SegmentCalibration* seg,
                                               CommandSupervisorT<2>& supervisor, int command_delay = 0) {
  return rigSignalPathOf<2, Reference>(seg, 2, supervisor, command_delay);
}

/// Adapts VirtualRig2 (plant layer) to the board emulator.
class VirtualRigPlant : public io::BoardPlant {
 public:
  VirtualRigPlant(const RigConfig& c);
  /// With the virtual rig's settings given (e.g. virtualRigConfig(c) with a camera dropout).
  VirtualRigPlant(const RigConfig& c, const VirtualRigConfig& v);
  void setCommand(const double p_cmd[2]) override { rig_.setCommand(Vec2(p_cmd[0], p_cmd[1])); }
  void advance(double) override {
    rig_.advance();
    if (on_advance_) on_advance_(rig_);
  }
  /// Called after every plant sample (the tip sender hooks the camera's frames here).
  void onAdvance(std::function<void(const VirtualRig2&)> f) { on_advance_ = std::move(f); }
  void read(double q[2], double p[2]) const override;
  void vent() override { rig_.setCommand(Vec2::Zero()); }
  VirtualRig2& rig() { return rig_; }

 private:
  VirtualRig2 rig_;
  std::function<void(const VirtualRig2&)> on_advance_;
};

/// The plant's true (deflected) tip at every board sample, written at exit as a CSV
/// (softgrip-virtual-rig --truth-log): softgrip-rig's log has only the camera's tip, so a
/// Cartesian run over the wire is judged by the truth through this file, joined on the board
/// clock. Row k is the k-th sample, stamped as the board stamps it: k periods of whole us.
class TipTruthLog {
 public:
  /// period_us: the board's sample period [us]; rows: how many to keep room for.
  TipTruthLog(std::int64_t period_us, std::size_t rows);
  void onSample(const VirtualRig2& rig) { rows_.push_back({rig.time(), rig.tip()}); }
  /// Columns board_time_us, t [s], x_tip, y_tip [m] (finger base frame), 17 significant
  /// digits. @throw std::runtime_error naming the path when it cannot be written.
  void write(const std::string& path) const;
  std::size_t size() const { return rows_.size(); }

 private:
  struct Row {
    double t;
    Vec2 tip;
  };
  std::int64_t period_us_;
  std::vector<Row> rows_;
};

}  // namespace softgrip::apps
