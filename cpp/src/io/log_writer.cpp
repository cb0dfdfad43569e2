#include "softgrip/rt/log_writer.hpp"

#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>

namespace softgrip::rt {

const char* LogWriter::header() {
  return "t,p_cmd_1,p_1,q_1,p_cmd_2,p_2,q_2,qd_1,qd_2,latency_us,exec_us,frame_age_us,overrun,"
         "board_time_us,seq\n";
}

LogWriter::LogWriter(const std::string& path, std::size_t capacity_rows) : ring_(capacity_rows) {
  if (!path.empty()) {
    file_ = std::fopen(path.c_str(), "w");
    if (file_ == nullptr) throw std::runtime_error("cannot create log " + path + ": " + std::strerror(errno));
    std::setvbuf(file_, nullptr, _IOFBF, 1 << 16);
    std::fputs(header(), file_);
  }
  thread_ = std::thread([this] { threadMain(); });
}

LogWriter::~LogWriter() { close(); }

void LogWriter::drain() {
  LogRow r;
  while (ring_.pop(r)) {
    if (file_ != nullptr) {
      std::fprintf(file_, "%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.1f,%.1f,%.1f,%u,%u,%u\n", r.t,
                   r.p_cmd[0], r.p[0], r.q[0], r.p_cmd[1], r.p[1], r.q[1], r.qd[0], r.qd[1], r.latency_us,
                   r.exec_us, r.frame_age_us, static_cast<unsigned>(r.overrun), r.board_time_us,
                   static_cast<unsigned>(r.seq));
    }
    written_.fetch_add(1, std::memory_order_relaxed);
  }
}

void LogWriter::threadMain() {
  while (!stop_.load(std::memory_order_acquire)) {
    drain();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  drain();
}

void LogWriter::close() {
  if (closed_) return;
  closed_ = true;
  stop_.store(true, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
  if (file_ != nullptr) {
    std::fflush(file_);
    std::fclose(file_);
    file_ = nullptr;
  }
}

}  // namespace softgrip::rt
