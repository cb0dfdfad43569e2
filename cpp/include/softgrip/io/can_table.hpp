// The one table of the protocol's CAN messages (docs/protocol.md, "CAN mapping"): ids, names,
// lengths and every signal's bit position. The C++ CAN codec (can_mapping.cpp) packs and
// unpacks frames from it, and docs/softgrip.dbc is generated from it (scripts/gen_dbc.py,
// through softgrip._core.io.can_table()), so the DBC cannot drift from what goes on the bus.
// Channel counts travel in groups of four 12-bit counts per CAN frame.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "softgrip/io/messages.hpp"

namespace softgrip::io {

constexpr int kCanGroupChannels = 4;                          ///< counts per sensor / valve CAN frame
constexpr int kCanGroups = kMaxChannels / kCanGroupChannels;  ///< frames for kMaxChannels channels
constexpr std::uint16_t kCanCountMax = 4095;                  ///< 12-bit counts on CAN

/// Base ids; a grouped message of channel group g (channels 4g..4g+3) has id base + g.
enum CanId : std::uint32_t {
  kCanVent = 0x001,  ///< highest priority: venting wins arbitration
  kCanError = 0x002,
  kCanHello = 0x010,
  kCanHelloAck = 0x011,
  kCanSensorFlex = 0x100,      ///< + group
  kCanSensorPressure = 0x110,  ///< + group
  kCanSensorTime = 0x120,      ///< completes a sensor sample
  kCanValveCommand = 0x200,    ///< + group
  kCanHeartbeat = 0x300,
};

/// One signal, little endian ("@1+" in DBC terms), unsigned.
struct CanSignal {
  std::string name;
  int start = 0, bits = 0;
  std::string unit, comment;
  std::vector<std::pair<int, std::string>> choices;  ///< value names (DBC VAL_)
  std::uint64_t max() const { return bits >= 64 ? ~0ull : (1ull << bits) - 1; }
};

struct CanMessageSpec {
  std::uint32_t id = 0;
  std::string name;
  int dlc = 0;
  bool from_host = false;          ///< sender HOST (else BOARD)
  std::vector<CanSignal> signals;  ///< in the codec's value order; signals[0] is always seq
  std::string comment;
};
constexpr int kMaxCanSignals = 6;  ///< most signals of one message

/// Every CAN message of the protocol, in id order. Built once at program start.
const std::vector<CanMessageSpec>& canTable();
/// The message with this id, nullptr if it is not one of ours (another node on the bus).
const CanMessageSpec* canMessage(std::uint32_t id);

}  // namespace softgrip::io
