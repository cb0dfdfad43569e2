#include "softgrip/io/can_table.hpp"

namespace softgrip::io {

namespace {
CanSignal seq() { return {"seq", 0, 8, "", "low byte of the sender's sequence number", {}}; }

// Four 12-bit counts of channels 4g..4g+3 named <kind>_<channel>, from bit `from`.
void addCounts(std::vector<CanSignal>& s, const char* kind, int g, int from) {
  for (int i = 0; i < kCanGroupChannels; ++i)
    s.push_back({std::string(kind) + "_" + std::to_string(kCanGroupChannels * g + i), from + 12 * i, 12, "counts",
                 "", {}});
}

std::vector<CanMessageSpec> build() {
  std::vector<CanMessageSpec> t;
  t.push_back({kCanVent, "VENT", 1, true, {seq()}, "Open every chamber to atmosphere now. Lowest id: wins arbitration."});
  t.push_back({kCanError, "ERROR", 5, false, {seq(), {"code", 8, 16, "", "", {}}, {"detail", 24, 16, "", "", {}}},
               "The board detected a fault."});
  t.push_back({kCanHello, "HELLO", 5, true, {seq(), {"version", 8, 16, "", "", {}}, {"flags", 24, 16, "", "", {}}},
               "Start of the handshake: the host's protocol version."});
  t.push_back({kCanHelloAck, "HELLO_ACK", 8, false,
               {seq(), {"version", 8, 16, "", "", {}}, {"n_flex", 24, 8, "", "flex channels served, 1..16", {}},
                {"n_pressure", 32, 8, "", "pressure channels served, 1..16", {}},
                {"n_valves", 40, 8, "", "valve channels served, 1..16", {}},
                {"sample_rate_hz", 48, 16, "Hz", "", {}}},
               "Handshake answer: the board's protocol version, channel counts and sample rate."});
  for (int g = 0; g < kCanGroups; ++g) {
    CanMessageSpec f{kCanSensorFlex + static_cast<std::uint32_t>(g), "SENSOR_FLEX_" + std::to_string(g), 7, false,
                     {seq()}, "Flex sensor ADC counts (12 bit) of channels " + std::to_string(4 * g) + ".." +
                                  std::to_string(4 * g + 3) + "; sent only if the sample carries channel " +
                                  std::to_string(4 * g) + "."};
    addCounts(f.signals, "flex", g, 8);
    t.push_back(f);
  }
  for (int g = 0; g < kCanGroups; ++g) {
    CanMessageSpec p{kCanSensorPressure + static_cast<std::uint32_t>(g), "SENSOR_PRESSURE_" + std::to_string(g), 7,
                     false, {seq()}, "Pressure sensor ADC counts (12 bit) of channels " + std::to_string(4 * g) +
                                         ".." + std::to_string(4 * g + 3) + "."};
    addCounts(p.signals, "pressure", g, 8);
    t.push_back(p);
  }
  t.push_back({kCanSensorTime, "SENSOR_TIME", 8, false,
               {seq(), {"board_time_us", 8, 32, "us", "", {}},
                {"status", 40, 16, "", "bit 0 ADC overrun, bit 1 valves vented, bit 2 reading invalid", {}},
                {"channels", 56, 8, "", "flex and pressure channels of the sample, 1..16", {}}},
               "Board timestamp, status and channel count of the sample; completes the sample with the same seq."});
  for (int g = 0; g < kCanGroups; ++g) {
    CanMessageSpec v{kCanValveCommand + static_cast<std::uint32_t>(g), "VALVE_COMMAND_" + std::to_string(g), 8, true,
                     {seq(), {"channels", 8, 8, "", "valve channels of the command, 1..16", {}}},
                     "Valve set-points in DAC counts (12 bit) of channels " + std::to_string(4 * g) + ".." +
                         std::to_string(4 * g + 3) + "; the last group of the command completes it."};
    addCounts(v.signals, "valve", g, 16);
    t.push_back(v);
  }
  t.push_back({kCanHeartbeat, "HEARTBEAT", 7, false,
               {seq(), {"time_us", 8, 32, "us", "", {}},
                {"state", 40, 8, "", "", {{0, "Idle"}, {1, "Streaming"}, {2, "Vented"}, {3, "Fault"}}},
                {"error_count", 48, 8, "", "", {}}},
               "Alive and state."});
  return t;
}

const std::vector<CanMessageSpec> kTable = build();  // at program start, never on the loop's path
}  // namespace

const std::vector<CanMessageSpec>& canTable() { return kTable; }

const CanMessageSpec* canMessage(std::uint32_t id) {
  for (const CanMessageSpec& m : kTable)
    if (m.id == id) return &m;
  return nullptr;
}

}  // namespace softgrip::io
