// The controller host's end of the UDP tip stream (docs/protocol.md, "Tip stream"): a
// non-blocking socket bound to host:port that poll() drains once per control period. Every
// pending datagram is decoded with the tip codec; refused ones are counted by reason and
// dropped, datagrams of another finger or older than the newest one (by camera seq) are
// counted and dropped, and the newest sample (valid or not) is kept. poll() makes no heap
// allocation: the receive buffer is a member.
#pragma once

#include <cstdint>
#include <string>

#include "softgrip/io/tip_datagram.hpp"

namespace softgrip::io {

struct TipReceiverCounts {
  std::uint64_t received = 0;       ///< datagrams read from the socket
  std::uint64_t accepted = 0;       ///< became the newest sample
  std::uint64_t malformed = 0;      ///< bad length, CRC or field
  std::uint64_t foreign_version = 0;
  std::uint64_t foreign_finger = 0; ///< a well-formed tip of another finger
  std::uint64_t out_of_order = 0;   ///< camera seq not newer than the newest sample's
  std::uint64_t dropped() const { return malformed + foreign_version + foreign_finger + out_of_order; }
};

/// What the rig loop reads the tip from: the UDP receiver, or a scripted source in tests.
class TipSource {
 public:
  virtual ~TipSource() = default;
  /// Takes in everything that arrived since the last call, without blocking or allocating.
  /// Returns true if a new sample arrived.
  virtual bool poll() = 0;
  virtual bool hasSample() const = 0;
  /// The newest accepted sample (valid or not); meaningful when hasSample().
  virtual const TipSample& newest() const = 0;
  virtual bool hasValid() const = 0;
  /// The newest accepted VALID sample; meaningful when hasValid().
  virtual const TipSample& newestValid() const = 0;
  virtual TipReceiverCounts counts() const = 0;
};

class TipReceiver final : public TipSource {
 public:
  /// Binds a UDP socket to "HOST:PORT" (numeric IPv4; PORT 0: any free port, see port()) and
  /// keeps the samples of `finger`. @throw TransportError (bind/socket failure),
  /// std::invalid_argument (bad address or finger).
  TipReceiver(const std::string& bind, int finger = 0);
  ~TipReceiver();
  TipReceiver(const TipReceiver&) = delete;
  TipReceiver& operator=(const TipReceiver&) = delete;

  /// Reads every pending datagram without blocking. Returns true if a new sample arrived.
  bool poll() override;
  bool hasSample() const override { return have_; }
  const TipSample& newest() const override { return newest_; }
  const TipSample& newestValid() const override { return newest_valid_; }
  bool hasValid() const override { return have_valid_; }
  TipReceiverCounts counts() const override { return counts_; }
  int port() const { return port_; }
  std::string describe() const { return bind_; }

 private:
  int fd_ = -1, port_ = 0, finger_ = 0;
  std::string bind_;
  bool have_ = false, have_valid_ = false;
  TipSample newest_{}, newest_valid_{};
  TipReceiverCounts counts_;
  std::uint8_t buf_[512] = {};  // larger than a datagram: an oversize one is seen as such
};

/// Splits "HOST:PORT" into a numeric IPv4 address and a port. @throw std::invalid_argument.
void parseHostPort(const std::string& s, std::string& host, int& port);

}  // namespace softgrip::io
