// A board played from a script: each message is delivered once the loop's clock reaches its
// time, and everything the host sends is recorded with the time it was sent. With the
// SteppedClock it runs the real RigLoop - admission, watchdog, supervisor, controller - faster
// than real time against any sequence of seqs, board timestamps, versions and host stalls a
// test can write down (tests/cpp/io/test_rig_loop_scripted.cpp, the hypothesis property in
// tests/python/test_rig_loop_property.py), or replays a board's captured traffic.
#pragma once

#include <cstdint>
#include <vector>

#include "softgrip/io/transport.hpp"
#include "softgrip/rt/loop_clock.hpp"

namespace softgrip::io {

struct ScriptedMessage {
  std::int64_t at_ns = 0;                 ///< delivered once the clock reads at least this
  std::uint8_t version = kProtocolVersion;  ///< another value: a CRC-valid foreign frame
  Message message;
};

struct SentMessage {
  std::int64_t at_ns = 0;
  Message message;
};

class ReplayTransport final : public Transport {
 public:
  /// `script` must be sorted by at_ns. A receive() that waits (timeout > 0) with nothing due
  /// moves the clock on to the next delivery or to the end of the timeout, as time would.
  ReplayTransport(rt::SteppedClock& clock, std::vector<ScriptedMessage> script);

  bool send(const Message& m) override;
  RecvStatus receive(Message& out, std::chrono::nanoseconds timeout) override;
  LinkStats stats() const override { return stats_; }
  std::string describe() const override { return "scripted board"; }

  const std::vector<SentMessage>& sent() const { return sent_; }

 private:
  rt::SteppedClock& clock_;
  std::vector<ScriptedMessage> script_;
  std::size_t next_ = 0;
  std::vector<SentMessage> sent_;
  LinkStats stats_;
};

}  // namespace softgrip::io
