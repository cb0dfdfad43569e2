// Serial transport on a real pty (termios raw mode, poll timeouts, hang-up detection) and
// the SocketCAN transport (a clear error without the interface; a round trip on vcan0 where
// the kernel has vcan).
#include <gtest/gtest.h>
#include <pty.h>
#include <unistd.h>

#include <net/if.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <memory>

#include "softgrip/io/errors.hpp"
#include "softgrip/io/serial_transport.hpp"
#include "softgrip/io/socketcan_transport.hpp"

using namespace softgrip::io;
using namespace std::chrono;

namespace {
struct Pty {
  int master = -1, slave = -1;
  char name[128] = {};
  Pty() { EXPECT_EQ(openpty(&master, &slave, name, nullptr, nullptr), 0); }
};
std::int64_t msSince(steady_clock::time_point t0) {
  return duration_cast<milliseconds>(steady_clock::now() - t0).count();
}
}  // namespace

TEST(SerialTransport, MessagesCrossARealPtyInBothDirections) {
  Pty pty;
  SerialTransport host(pty.name, 1000000);  // opened by path, as softgrip-rig does
  ::close(pty.slave);
  auto board = SerialTransport::fromFd(pty.master, "master");
  SensorFrame f;
  f.flex = {1, 0, 0x100, 0xFFFF};  // zero bytes inside: COBS must carry them
  for (std::uint16_t s = 0; s < 200; ++s) ASSERT_TRUE(board.send(Message{s, f}));
  Message m;
  for (std::uint16_t s = 0; s < 200; ++s) {
    ASSERT_EQ(host.receive(m, milliseconds(100)), RecvStatus::Message);
    ASSERT_EQ(m.seq, s);
    ASSERT_TRUE(m.payload == Payload(f));
  }
  ASSERT_TRUE(host.send(Message{7, Vent{}}));
  ASSERT_EQ(board.receive(m, milliseconds(100)), RecvStatus::Message);
  EXPECT_TRUE(std::holds_alternative<Vent>(m.payload));
}

TEST(SerialTransport, ReceiveTimesOutAfterTheGivenTime) {
  Pty pty;
  auto host = SerialTransport::fromFd(pty.slave, "slave");
  Message m;
  const auto t0 = steady_clock::now();
  EXPECT_EQ(host.receive(m, milliseconds(30)), RecvStatus::Timeout);
  // (a lower bound only: a host stall can lengthen the wait, never shorten it)
  EXPECT_GE(msSince(t0), 29);
  ::close(pty.master);
}

TEST(SerialTransport, PeerHangUpIsATransportError) {
  Pty pty;
  auto board = SerialTransport::fromFd(pty.master, "master");
  ::close(pty.slave);  // the host side is gone
  Message m;
  EXPECT_THROW(board.receive(m, milliseconds(50)), TransportError);
}

TEST(SerialTransport, MissingDeviceAndBadBaudAreClearErrors) {
  try {
    SerialTransport t("/dev/does-not-exist-softgrip", 115200);
    FAIL();
  } catch (const TransportError& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/does-not-exist-softgrip"), std::string::npos);
  }
  Pty pty;
  try {
    SerialTransport t(pty.name, 12345);
    FAIL();
  } catch (const TransportError& e) {
    EXPECT_NE(std::string(e.what()).find("unsupported baud rate 12345"), std::string::npos);
  }
}

TEST(SerialTransport, GarbageBetweenFramesIsCountedAndSkipped) {
  Pty pty;
  auto host = SerialTransport::fromFd(pty.slave, "slave");
  auto board = SerialTransport::fromFd(pty.master, "master");
  const std::uint8_t junk[] = {0x13, 0x37, 0x00, 0x42, 0x00};
  board.sendRaw(junk, sizeof(junk));
  board.send(Message{1, Heartbeat{}});
  Message m;
  ASSERT_EQ(host.receive(m, milliseconds(100)), RecvStatus::Message);
  EXPECT_TRUE(std::holds_alternative<Heartbeat>(m.payload));
  EXPECT_EQ(host.stats().frames_rejected, 2u);
}

TEST(SocketCanTransport, MissingInterfaceIsAClearError) {
  try {
    SocketCanTransport t("sgnocan0");
    FAIL();
  } catch (const TransportError& e) {
    const std::string w = e.what();
    // either the kernel has no CAN at all, or it names the interface
    EXPECT_TRUE(w.find("'sgnocan0' not found") != std::string::npos ||
                w.find("no SocketCAN") != std::string::npos)
        << w;
  }
}

TEST(SocketCanTransport, RoundTripOnVcan0WhenPresent) {
  const char* ifname = std::getenv("SOFTGRIP_VCAN") ? std::getenv("SOFTGRIP_VCAN") : "vcan0";
  // Skip only when the kernel has no interface of that name; with one, a transport that
  // fails to open it is a failure, not a skip.
  if (if_nametoindex(ifname) == 0)
    GTEST_SKIP() << "no network interface " << ifname << " on this machine (if_nametoindex: "
                 << std::strerror(errno) << "); create one with 'ip link add dev " << ifname
                 << " type vcan' where the kernel has the vcan module";
  auto a = std::make_unique<SocketCanTransport>(ifname);
  auto b = std::make_unique<SocketCanTransport>(ifname);
  SensorFrame f;
  f.flex = {1, 2, 3, 4095};
  f.board_time_us = 77;
  ASSERT_TRUE(a->send(Message{9, f}));
  Message m;
  ASSERT_EQ(b->receive(m, milliseconds(200)), RecvStatus::Message);
  EXPECT_TRUE(m.payload == Payload(f));
}
