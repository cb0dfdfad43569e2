// The live view's feed (docs/views.md): the rows of the run's record, sent as UDP datagrams to
// one address while the run goes on. It rides on the log thread (LogWriter::attach), so the
// control thread does nothing more than it does for the log: it pushes its row into the log's
// lock-free ring and goes on. Sends are non-blocking; a datagram the socket refuses is dropped
// and its rows counted (rowsDropped()), never retried or waited for.
//
// Datagram (little-endian): "SGRL", version u8 (kRecordFeedVersion), kind u8, u16 0, run id u32,
//   kind 1 (header): the record's CSV header block (LogWriter::header()), UTF-8, sent when the
//     publisher starts and every kHeaderEveryMs after, so a view started late learns the columns;
//   kind 2 (rows): first row index u64 (the row's 0-based data line in the log), rows u32,
//     columns u32, then rows x columns float64 in the record's column order.
#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "softgrip/rt/log_writer.hpp"

namespace softgrip::rt {

inline constexpr std::uint8_t kRecordFeedVersion = 1;
inline constexpr std::uint8_t kFeedHeader = 1, kFeedRows = 2;
/// Row payload per datagram at most (a few rows of a wide record; below any loopback MTU).
inline constexpr std::size_t kFeedMaxPayload = 8192;
inline constexpr int kHeaderEveryMs = 500;

class RecordPublisher : public RowSink {
 public:
  /// Sends to `address` ("HOST:PORT", numeric IPv4) the rows of a record whose header block is
  /// `header` with `columns` columns. @throw std::invalid_argument for a bad address,
  /// std::runtime_error if no socket can be opened.
  RecordPublisher(const std::string& address, const std::string& header, std::size_t columns);
  ~RecordPublisher() override;
  RecordPublisher(const RecordPublisher&) = delete;
  RecordPublisher& operator=(const RecordPublisher&) = delete;

  void row(std::uint64_t index, const double* values, std::size_t n) override;
  void flush() override;

  std::uint64_t rowsSent() const { return rows_sent_.load(); }
  std::uint64_t rowsDropped() const { return rows_dropped_.load(); }
  std::uint64_t datagramsSent() const { return datagrams_.load(); }
  const std::string& address() const { return address_; }
  std::uint32_t runId() const { return run_id_; }

 private:
  void prefix(std::uint8_t kind);
  bool send();
  void sendHeader();
  void sendRows();

  int fd_ = -1;
  unsigned char addr_[16] = {};  // sockaddr_in
  std::string address_, header_;
  std::size_t columns_, rows_per_datagram_;
  std::uint32_t run_id_;
  std::vector<unsigned char> buf_;
  std::uint64_t first_ = 0;
  std::uint32_t pending_ = 0;
  std::chrono::steady_clock::time_point last_header_;
  std::atomic<std::uint64_t> rows_sent_{0}, rows_dropped_{0}, datagrams_{0};
};

}  // namespace softgrip::rt
