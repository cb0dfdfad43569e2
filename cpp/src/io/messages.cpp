#include "softgrip/io/messages.hpp"

namespace softgrip::io {

namespace {
template <class... F> struct Overload : F... { using F::operator()...; };
template <class... F> Overload(F...) -> Overload<F...>;

// Only the channels a message carries are part of it.
bool sameCounts(const Counts& a, const Counts& b, int channels) {
  for (int i = 0; i < channels && i < kMaxChannels; ++i)
    if (a[i] != b[i]) return false;
  return true;
}
}  // namespace

MsgType typeOf(const Payload& p) {
  return std::visit(Overload{
                        [](const Hello&) { return MsgType::Hello; },
                        [](const HelloAck&) { return MsgType::HelloAck; },
                        [](const SensorFrame&) { return MsgType::SensorFrame; },
                        [](const ValveCommand&) { return MsgType::ValveCommand; },
                        [](const Vent&) { return MsgType::Vent; },
                        [](const Heartbeat&) { return MsgType::Heartbeat; },
                        [](const ErrorReport&) { return MsgType::Error; },
                    },
                    p);
}

std::size_t payloadSize(std::uint8_t type, int channels) {
  const std::size_t n = static_cast<std::size_t>(channels);
  switch (static_cast<MsgType>(type)) {
    case MsgType::Hello: return 4;
    case MsgType::HelloAck: return 8;
    case MsgType::SensorFrame: return kSensorFrameFixed + 4 * n;  // flex[n], pressure[n]
    case MsgType::ValveCommand: return kValveCommandFixed + 2 * n;
    case MsgType::Vent: return 0;
    case MsgType::Heartbeat: return 6;
    case MsgType::Error: return 4;
  }
  return 0;
}

std::size_t maxPayloadSize(std::uint8_t type) { return payloadSize(type, kMaxChannels); }

const char* typeName(std::uint8_t type) {
  switch (static_cast<MsgType>(type)) {
    case MsgType::Hello: return "Hello";
    case MsgType::HelloAck: return "HelloAck";
    case MsgType::SensorFrame: return "SensorFrame";
    case MsgType::ValveCommand: return "ValveCommand";
    case MsgType::Vent: return "Vent";
    case MsgType::Heartbeat: return "Heartbeat";
    case MsgType::Error: return "Error";
  }
  return "unknown";
}

bool operator==(const Payload& a, const Payload& b) {
  if (a.index() != b.index()) return false;
  return std::visit(Overload{
                        [&](const Hello& x) {
                          const auto& y = std::get<Hello>(b);
                          return x.version == y.version && x.flags == y.flags;
                        },
                        [&](const HelloAck& x) {
                          const auto& y = std::get<HelloAck>(b);
                          return x.version == y.version && x.n_flex == y.n_flex &&
                                 x.n_pressure == y.n_pressure && x.n_valves == y.n_valves &&
                                 x.sample_rate_hz == y.sample_rate_hz;
                        },
                        [&](const SensorFrame& x) {
                          const auto& y = std::get<SensorFrame>(b);
                          return x.board_time_us == y.board_time_us && x.channels == y.channels &&
                                 sameCounts(x.flex, y.flex, x.channels) &&
                                 sameCounts(x.pressure, y.pressure, x.channels) && x.status == y.status;
                        },
                        [&](const ValveCommand& x) {
                          const auto& y = std::get<ValveCommand>(b);
                          return x.channels == y.channels && sameCounts(x.valve, y.valve, x.channels);
                        },
                        [&](const Vent&) { return true; },
                        [&](const Heartbeat& x) {
                          const auto& y = std::get<Heartbeat>(b);
                          return x.time_us == y.time_us && x.state == y.state && x.error_count == y.error_count;
                        },
                        [&](const ErrorReport& x) {
                          const auto& y = std::get<ErrorReport>(b);
                          return x.code == y.code && x.detail == y.detail;
                        },
                    },
                    a);
}

}  // namespace softgrip::io
