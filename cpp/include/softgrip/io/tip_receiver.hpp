// The controller host's end of the UDP tip stream (docs/protocol.md, "Tip stream"): a
// non-blocking socket bound to host:port that poll() drains once per control period. Every
// pending datagram is decoded with the tip codec; refused ones are counted by reason and
// dropped, datagrams of a finger it does not serve or older than that finger's newest one (by
// camera seq) are counted and dropped, and per finger the newest sample (valid or not) and the
// newest valid one are kept. poll() makes no heap allocation: the receive buffer and the
// per-finger state are members.
#pragma once

#include <cstdint>
#include <string>

#include "softgrip/io/tip_datagram.hpp"

namespace softgrip::io {

/// How far a tip's capture time may be ahead of the receiving host's clock [us]: the tracker
/// and the rig share a host, or clocks synchronised to a few ms. A tip from further ahead is a
/// clock (or a sender) that lies: it is refused, never used, and never counts as fresh for
/// the tip watchdog (a sample from the future would never grow old).
constexpr std::int64_t kTipMaxLeadUs = 20000;

struct TipReceiverCounts {
  std::uint64_t received = 0;       ///< datagrams read from the socket
  std::uint64_t accepted = 0;       ///< became the newest sample
  std::uint64_t malformed = 0;      ///< bad length, CRC or field
  std::uint64_t foreign_version = 0;
  std::uint64_t foreign_finger = 0; ///< a well-formed tip of another finger
  std::uint64_t out_of_order = 0;   ///< camera seq not newer than the newest sample's
  std::uint64_t from_future = 0;    ///< captured more than kTipMaxLeadUs after the host's now
  std::uint64_t dropped() const { return malformed + foreign_version + foreign_finger + out_of_order + from_future; }
};

/// What the rig loop reads the tips from: the UDP receiver, or a scripted source in tests.
/// It serves fingers() fingers in slots 0 .. fingers() - 1 (the run's fingers, in order).
class TipSource {
 public:
  virtual ~TipSource() = default;
  /// Takes in everything that arrived since the last call, without blocking or allocating,
  /// judging capture times against the host's now_us (CLOCK_MONOTONIC [us]).
  /// Returns true if a new sample arrived.
  virtual bool poll(std::int64_t now_us) = 0;
  /// How many fingers it serves (slots).
  virtual int fingers() const = 0;
  virtual bool hasSample(int slot) const = 0;
  /// The newest accepted sample of a slot (valid or not); meaningful when hasSample(slot).
  virtual const TipSample& newest(int slot) const = 0;
  virtual bool hasValid(int slot) const = 0;
  /// The newest accepted VALID sample of a slot; meaningful when hasValid(slot).
  virtual const TipSample& newestValid(int slot) const = 0;
  virtual TipReceiverCounts counts() const = 0;
  // A single finger's (slot 0).
  bool hasSample() const { return hasSample(0); }
  const TipSample& newest() const { return newest(0); }
  bool hasValid() const { return hasValid(0); }
  const TipSample& newestValid() const { return newestValid(0); }
};

/// As a TipSource, slot i is finger id first + i of the fingers it serves.
class TipReceiver final : public TipSource {
 public:
  /// Binds a UDP socket to "HOST:PORT" (numeric IPv4; PORT 0: any free port, see port()) and
  /// keeps the samples of fingers [finger, finger + fingers) (within 0..kTipFingers-1).
  /// @throw TransportError (bind/socket failure), std::invalid_argument (bad address or fingers).
  TipReceiver(const std::string& bind, int finger = 0, int fingers = 1);
  ~TipReceiver();
  TipReceiver(const TipReceiver&) = delete;
  TipReceiver& operator=(const TipReceiver&) = delete;

  /// Reads every pending datagram without blocking; a tip captured more than kTipMaxLeadUs
  /// after now_us is refused (from_future). Returns true if a new sample arrived.
  bool poll(std::int64_t now_us) override;
  /// The same, now being this host's CLOCK_MONOTONIC.
  bool poll();
  int fingers() const override { return fingers_; }
  /// Per slot (0 .. fingers() - 1: finger id first() + slot). @throw std::out_of_range for
  /// another slot (a caller's mistake).
  bool hasSample(int slot) const override { return at(slot).have; }
  const TipSample& newest(int slot) const override { return at(slot).newest; }
  bool hasValid(int slot) const override { return at(slot).have_valid; }
  const TipSample& newestValid(int slot) const override { return at(slot).newest_valid; }
  using TipSource::hasSample;
  using TipSource::hasValid;
  using TipSource::newest;
  using TipSource::newestValid;
  TipReceiverCounts counts() const override { return counts_; }
  /// Whether it keeps the tips of this finger id.
  bool serves(int finger) const { return finger >= first_ && finger < first_ + fingers_; }
  int first() const { return first_; }
  int port() const { return port_; }
  std::string describe() const { return bind_; }

 private:
  struct Finger {
    bool have = false, have_valid = false;
    TipSample newest{}, newest_valid{};
  };
  const Finger& at(int slot) const;
  int fd_ = -1, port_ = 0, first_ = 0, fingers_ = 1;
  std::string bind_;
  Finger finger_[kTipFingers];  // index: slot = finger id - first_
  TipReceiverCounts counts_;
  std::uint8_t buf_[512] = {};  // larger than a datagram: an oversize one is seen as such
};

/// Splits "HOST:PORT" into a numeric IPv4 address and a port. @throw std::invalid_argument.
void parseHostPort(const std::string& s, std::string& host, int& port);

}  // namespace softgrip::io
