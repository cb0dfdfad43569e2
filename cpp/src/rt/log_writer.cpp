#include "softgrip/rt/log_writer.hpp"

#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>

namespace softgrip::rt {

std::vector<std::string> LogWriter::signalColumns(const std::vector<std::string>& names) {
  if (names.size() > static_cast<std::size_t>(kMaxLogSignals))
    throw std::invalid_argument("the controller has " + std::to_string(names.size()) +
                                " signals; the rig log carries at most " + std::to_string(kMaxLogSignals) +
                                " (rt::kMaxLogSignals)");
  std::vector<std::string> cols;
  for (std::size_t i = 0; i < names.size(); ++i) {
    std::string c = "ctrl_";
    if (names[i].empty()) c += "signal_" + std::to_string(i + 1);
    for (const char ch : names[i]) c += std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' ? ch : '_';
    for (std::size_t j = 0; j < cols.size(); ++j)
      if (cols[j] == c)
        throw std::invalid_argument("controller signals " + std::to_string(j + 1) + " ('" + names[j] + "') and " +
                                    std::to_string(i + 1) + " ('" + names[i] + "') both give the log column " + c);
    cols.push_back(c);
  }
  return cols;
}

LogWriter::LogWriter(const std::string& path, const std::vector<std::string>& signal_names, LogSpace space,
                     std::size_t capacity_rows)
    : ring_(capacity_rows), space_(space) {
  header_ = space == LogSpace::Tip
                ? "t,p_cmd_1,p_1,q_1,p_cmd_2,p_2,q_2,latency_us,exec_us,frame_age_us,overrun,"
                  "board_time_us,seq,tip_t,tip_x,tip_y,tip_valid,xd_1,xd_2"
                : space == LogSpace::Joint
                ? "t,p_cmd_1,p_1,q_1,p_cmd_2,p_2,q_2,qd_1,qd_2,latency_us,exec_us,frame_age_us,overrun,"
                  "board_time_us,seq"
                : "t,p_cmd_1,p_1,q_1,p_cmd_2,p_2,q_2,p_cmd_3,p_3,q_3,p_cmd_4,p_4,q_4,latency_us,exec_us,"
                  "frame_age_us,overrun,board_time_us,seq";
  if (space == LogSpace::Gripper)
    for (const std::string& c : ReferenceTraits<GripperReference>::names(4)) header_ += "," + c;
  for (const std::string& c : signalColumns(signal_names)) header_ += "," + c;
  header_ += "\n";
  signal_count_ = static_cast<int>(signal_names.size());
  if (!path.empty()) {
    file_ = std::fopen(path.c_str(), "w");
    if (file_ == nullptr) throw std::runtime_error("cannot create log " + path + ": " + std::strerror(errno));
    std::setvbuf(file_, nullptr, _IOFBF, 1 << 16);
    std::fputs(header_.c_str(), file_);
  }
  thread_ = std::thread([this] { threadMain(); });
}

LogWriter::~LogWriter() { close(); }

void LogWriter::drain() {
  LogRow r;
  while (ring_.pop(r)) {
    if (file_ != nullptr) {
      std::fprintf(file_, "%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f", r.t, r.p_cmd[0], r.p[0], r.q[0], r.p_cmd[1],
                   r.p[1], r.q[1]);
      if (space_ == LogSpace::Gripper)
        std::fprintf(file_, ",%.6f,%.6f,%.6f,%.6f,%.6f,%.6f", r.p_cmd[2], r.p[2], r.q[2], r.p_cmd[3], r.p[3], r.q[3]);
      if (space_ == LogSpace::Joint) std::fprintf(file_, ",%.6f,%.6f", r.qd[0], r.qd[1]);
      std::fprintf(file_, ",%.1f,%.1f,%.1f,%u,%u,%u", r.latency_us, r.exec_us, r.frame_age_us,
                   static_cast<unsigned>(r.overrun), r.board_time_us, static_cast<unsigned>(r.seq));
      // tip [m] to 0.1 um (%.7f): below the camera's resolution, as the angles' %.6f rad
      if (space_ == LogSpace::Tip)
        std::fprintf(file_, ",%.6f,%.7f,%.7f,%u,%.7f,%.7f", r.tip_t, r.tip_x[0], r.tip_x[1],
                     static_cast<unsigned>(r.tip_valid), r.xd[0], r.xd[1]);
      // the gripper's reference [m, m/s, m/s^2] to 0.1 um, as the tip's
      if (space_ == LogSpace::Gripper)
        for (double v : r.gripper_ref) std::fprintf(file_, ",%.7f", v);
      // signals span many decades (masses ~1e-2 kg, V_hat ~1e-6): significant digits, not decimals
      for (int i = 0; i < signal_count_; ++i) std::fprintf(file_, ",%.9g", r.signal[i]);
      std::fputc('\n', file_);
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
