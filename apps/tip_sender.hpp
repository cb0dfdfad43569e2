// softgrip-virtual-rig's tracker: sends the virtual rig's camera frames (one finger's; the
// gripper has one sender per finger) as tip datagrams
// (docs/protocol.md, "Tip stream") to the rig's tip receiver over UDP, one per released frame,
// stamped with the frame's capture time on CLOCK_MONOTONIC (the rig's clock on this host).
// Fault injection for the end-to-end tests: a window in which nothing is sent (the stream
// stops), a burst of malformed datagrams and one frame stamped in the future (a clock that lies).
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>

#include "softgrip/plant/virtual_rig.hpp"

namespace softgrip::apps {

struct TipSenderFaults {
  double silent_at_s = -1, silent_ms = 0;  ///< send nothing for silent_ms from rig time silent_at_s
  double malformed_at_s = -1;              ///< from then, malformed_count garbage datagrams
  int malformed_count = 20;                ///< (one per plant sample: bad CRC, short, foreign version)
  double future_at_s = -1, future_s = 20;  ///< the first frame from rig time future_at_s stamped future_s ahead
};

class TipSender {
 public:
  /// @throw std::invalid_argument (bad HOST:PORT), std::runtime_error (socket).
  TipSender(const std::string& to, int finger, const TipSenderFaults& faults);
  ~TipSender();
  TipSender(const TipSender&) = delete;
  TipSender& operator=(const TipSender&) = delete;
  /// After every plant sample: sends the camera's newest frame if it is new.
  void onSample(const VirtualRig2& rig) { onSample(rig.time(), rig.measurement().tips[0]); }
  /// The same for a camera sample `tip` seen at plant time t [s] (a gripper's finger).
  void onSample(double t, const TipSample& tip);
  std::uint64_t sent() const { return sent_; }
  std::uint64_t malformedSent() const { return malformed_sent_; }

 private:
  void send(const std::uint8_t* p, std::size_t n);
  int fd_ = -1, finger_ = 0;
  TipSenderFaults faults_;
  std::uint32_t last_seq_ = 0;
  bool have_seq_ = false, future_sent_ = false;
  std::uint64_t sent_ = 0, malformed_sent_ = 0;
  std::uint8_t buf_[64] = {};
  unsigned char addr_[16] = {};  // sockaddr_in
};

}  // namespace softgrip::apps
