#include "softgrip/rt/replay_transport.hpp"

#include <algorithm>
#include <stdexcept>

namespace softgrip::rt {

ReplayTransport::ReplayTransport(SteppedClock& clock, std::vector<ScriptedMessage> script)
    : clock_(clock), script_(std::move(script)) {
  if (!std::is_sorted(script_.begin(), script_.end(),
                      [](const ScriptedMessage& a, const ScriptedMessage& b) { return a.at_ns < b.at_ns; }))
    throw std::invalid_argument("ReplayTransport: the script must be sorted by delivery time");
  sent_.reserve(1 << 16);
}

bool ReplayTransport::send(const io::Message& m) {
  if (clock_.nowNs() >= refuse_from_ && clock_.nowNs() < refuse_until_) return false;
  sent_.push_back({clock_.nowNs(), m});
  return true;
}

io::RecvStatus ReplayTransport::receive(io::Message& out, std::chrono::nanoseconds timeout) {
  const std::int64_t now = clock_.nowNs();
  if (next_ >= script_.size() || script_[next_].at_ns > now) {
    if (timeout.count() <= 0) return io::RecvStatus::Timeout;
    const std::int64_t until = now + timeout.count();
    if (next_ >= script_.size() || script_[next_].at_ns > until) {
      clock_.advance(until - now);
      return io::RecvStatus::Timeout;
    }
    clock_.advance(script_[next_].at_ns - now);
  }
  const ScriptedMessage& s = script_[next_++];
  if (s.version != io::kProtocolVersion) {
    ++stats_.version_mismatches;
    stats_.last_foreign_version = s.version;
    return io::RecvStatus::ForeignVersion;
  }
  ++stats_.frames_ok;
  out = s.message;
  return io::RecvStatus::Message;
}

}  // namespace softgrip::rt
