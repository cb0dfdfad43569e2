// A board played from a script (rt, not io: it runs on the loop's SteppedClock): each message is delivered once the loop's clock reaches its
// time, and everything the host sends is recorded with the time it was sent. With the
// SteppedClock it runs the real RigLoop - admission, watchdog, supervisor, controller - faster
// than real time against any sequence of seqs, board timestamps, versions and host stalls a
// test can write down (tests/cpp/rt/test_rig_loop_scripted.cpp, the hypothesis property in
// tests/python/test_rig_loop_property.py), or replays a board's captured traffic.
#pragma once

#include <cstdint>
#include <vector>

#include "softgrip/io/transport.hpp"
#include "softgrip/rt/loop_clock.hpp"

namespace softgrip::rt {

struct ScriptedMessage {
  std::int64_t at_ns = 0;                 ///< delivered once the clock reads at least this
  std::uint8_t version = io::kProtocolVersion;  ///< another value: a CRC-valid foreign frame
  io::Message message;
};

struct SentMessage {
  std::int64_t at_ns = 0;
  io::Message message;
};

class ReplayTransport final : public io::Transport {
 public:
  /// `script` must be sorted by at_ns. A receive() that waits (timeout > 0) with nothing due
  /// moves the clock on to the next delivery or to the end of the timeout, as time would.
  ReplayTransport(SteppedClock& clock, std::vector<ScriptedMessage> script);

  bool send(const io::Message& m) override;
  io::RecvStatus receive(io::Message& out, std::chrono::nanoseconds timeout) override;
  io::LinkStats stats() const override { return stats_; }
  std::string describe() const override { return "scripted board"; }

  const std::vector<SentMessage>& sent() const { return sent_; }
  /// A full link from `from_ns` until `until_ns`: send() refuses (returns false, records nothing).
  void refuseSends(std::int64_t from_ns, std::int64_t until_ns) { refuse_from_ = from_ns, refuse_until_ = until_ns; }

 private:
  SteppedClock& clock_;
  std::vector<ScriptedMessage> script_;
  std::size_t next_ = 0;
  std::vector<SentMessage> sent_;
  std::int64_t refuse_from_ = 0, refuse_until_ = 0;
  io::LinkStats stats_;
};

}  // namespace softgrip::rt
