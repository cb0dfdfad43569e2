// HandModelT: a hand of K fingers of n segments each, placed by their base poses (hand_frame.hpp).
// A single finger is K = 1, the thesis's gripper K = 2 (HandFrame::gripper), a three-finger
// planar hand K = 3 (HandFrame::opposed(2, 1, ...)): one type, built by configuration.
//
// Segments, channels, references and log columns of a hand are stacked finger-major: entry
// finger * n + segment (both 0-based) is segment `segment` of finger `finger`. Every layer that
// stacks a hand's values (the hand rig, the fingerwise controller, the record, the wire's
// channel table) uses index() and these names, so K and n decide the layout and nothing else.
#pragma once

#include <string>
#include <vector>

#include "softgrip/model/finger_model.hpp"
#include "softgrip/model/hand_frame.hpp"

namespace softgrip {

template <int N>
class HandModelT {
 public:
  /// Each finger's gravity becomes `gravity` [m/s^2], given in the hand frame, seen from that
  /// finger's base frame (a finger turned in the hand feels gravity turned the other way).
  /// @throw InvalidParameter when the fingers and the frame disagree in number, or the
  ///        fingers differ in segment count.
  HandModelT(std::vector<FingerModelT<N>> finger_models, HandFrame frame, const Vec2& gravity = Vec2(0.0, 9.81))
      : fingers_(std::move(finger_models)), frame_(std::move(frame)) {
    if (int(fingers_.size()) != frame_.fingers())
      throw InvalidParameter("HandModel: " + std::to_string(fingers_.size()) + " finger models for a frame of " +
                             std::to_string(frame_.fingers()) + " fingers");
    for (int i = 0; i < fingers(); ++i) {
      FingerModelT<N>& f = fingers_[std::size_t(i)];
      if (f.n() != fingers_[0].n())
        throw InvalidParameter("HandModel: finger " + std::to_string(i + 1) + " has " + std::to_string(f.n()) +
                               " segments, finger 1 has " + std::to_string(fingers_[0].n()) +
                               " (every finger of a hand has the same number)");
      f.gravity = frame_.vectorToFinger(i, gravity);
      f.validate();
    }
  }

  int fingers() const { return int(fingers_.size()); }
  /// Segments per finger.
  int segments() const { return fingers_[0].n(); }
  /// Segments of the whole hand (K n): the length of its stacked q, p and command.
  int n() const { return fingers() * segments(); }
  /// Position of (finger, segment), both 0-based, in the hand's stacked vectors.
  int index(int finger, int segment) const { return finger * segments() + segment; }
  const FingerModelT<N>& finger(int i) const { return fingers_.at(std::size_t(i)); }
  const HandFrame& frame() const { return frame_; }

  /// "f2s1": the name of stacked entry i (1-based finger and segment), for columns and keys.
  std::string channelName(int i) const {
    return "f" + std::to_string(i / segments() + 1) + "s" + std::to_string(i % segments() + 1);
  }

 private:
  std::vector<FingerModelT<N>> fingers_;
  HandFrame frame_;
};

}  // namespace softgrip
