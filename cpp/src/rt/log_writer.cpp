#include "softgrip/rt/log_writer.hpp"

#include <pthread.h>
#include <sched.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>

namespace softgrip::rt {

namespace {
std::string jsonString(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') out += '\\', out += c;
    else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof(buf), "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
      out += buf;
    } else out += c;
  }
  return out + "\"";
}

// The log thread is started by the control thread after setupRealtime(), so it inherits its
// SCHED_FIFO priority and its CPU: at the loop's own priority, formatting, writing the file and
// sending the view's datagrams would hold the loop's wake-up back until the pass is done. It
// runs as a normal thread on any CPU instead (giving priority up needs no privilege).
void leaveRealTime() {
  sched_param sp{};
  sp.sched_priority = 0;
  pthread_setschedparam(pthread_self(), SCHED_OTHER, &sp);
  cpu_set_t all;
  CPU_ZERO(&all);
  const long n = sysconf(_SC_NPROCESSORS_ONLN);
  for (long c = 0; c < n && c < CPU_SETSIZE; ++c) CPU_SET(static_cast<int>(c), &all);
  pthread_setaffinity_np(pthread_self(), sizeof(all), &all);  // (a cpuset may narrow it: fine)
}

std::string groupNames(unsigned g) {
  std::string out;
  for (const auto& [bit, name] : record::kGroupNames)
    if (g & bit) out += (out.empty() ? "" : ",") + std::string(name);
  return out;
}
}  // namespace

record::Layout rigLayout(LogSpace space, const std::vector<std::string>& signal_names) {
  record::Layout l;
  l.fingers = space == LogSpace::Gripper ? 2 : 1;
  l.segments = 2;
  l.space = space;
  l.groups = record::kRigTiming | (space == LogSpace::Tip ? record::kTipSample : 0u);
  l.signals = signal_names;
  return l;
}

std::string LogWriter::headerBlock(const record::Layout& l, const std::vector<record::Column>& cols,
                                   const RecordSettings& settings) {
  std::string h = "# softgrip record " + std::to_string(record::kSchemaVersion) + "\n";
  h += "# fingers = " + std::to_string(l.fingers) + "\n";
  h += "# segments = " + std::to_string(l.segments) + "\n";
  h += std::string("# space = ") + record::spaceKey(l.space) + "\n";
  h += "# groups = " + groupNames(l.groups) + "\n";
  h += "# settings = {";
  for (std::size_t i = 0; i < settings.size(); ++i)
    h += (i ? ", " : "") + jsonString(settings[i].first) + ": " + jsonString(settings[i].second);
  h += "}\n# units = ";
  for (std::size_t i = 0; i < cols.size(); ++i) h += (i ? "," : "") + cols[i].unit;
  h += "\n";
  for (std::size_t i = 0; i < cols.size(); ++i) h += (i ? "," : "") + cols[i].name;
  return h + "\n";
}

LogWriter::LogWriter(const std::string& path, const record::Layout& layout, const RecordSettings& settings,
                     std::size_t capacity_rows)
    : ring_(capacity_rows), layout_(layout) {
  if (!(layout.groups & record::kRigTiming))
    throw std::invalid_argument("rig log: the layout must have the rig's timing columns (record::kRigTiming)");
  if ((layout.groups & (record::kTruth | record::kTipForce | record::kObject | record::kAnalysis)) != 0)
    throw std::invalid_argument("rig log: a rig row has no simulator truth, object or analysis columns");
  if ((layout.groups & record::kTipSample) && layout.fingers > kMaxLogTips)
    throw std::invalid_argument("rig log: a row carries the camera tips of at most " + std::to_string(kMaxLogTips) +
                                " fingers, not " + std::to_string(layout.fingers));
  const std::vector<record::Column> cols = record::columns(layout);  // throws on a bad layout or signals
  names_ = record::columnNames(cols);
  scratch_.resize(cols.size());
  header_ = headerBlock(layout, cols, settings);
  if (!path.empty()) {
    file_ = std::fopen(path.c_str(), "w");
    if (file_ == nullptr) throw std::runtime_error("cannot create log " + path + ": " + std::strerror(errno));
    std::setvbuf(file_, nullptr, _IOFBF, 1 << 16);
    std::fputs(header_.c_str(), file_);
  }
  thread_ = std::thread([this] { threadMain(); });
}

LogWriter::~LogWriter() { close(); }

void LogWriter::values(const LogRow& r, double* out) const {
  const int s = layout_.fingers * layout_.segments;
  double* v = out;
  *v++ = r.t;
  for (const double* a : {r.q, r.p, r.p_cmd})
    for (int i = 0; i < s; ++i) *v++ = a[i];
  const int nr = record::referenceCount(layout_.space, layout_.fingers, layout_.segments);
  for (int i = 0; i < nr; ++i) *v++ = r.reference[i];
  *v++ = r.fault;
  if (layout_.groups & record::kTipSample) {
    for (const double* a : {r.tip_t, r.tip_x, r.tip_y})
      for (int k = 0; k < layout_.fingers; ++k) *v++ = a[k];
    for (int k = 0; k < layout_.fingers; ++k) *v++ = r.tip_valid[k];
    for (int k = 0; k < layout_.fingers; ++k) *v++ = r.tip_seq[k];
  }
  for (double x : {r.latency_us, r.exec_us, r.frame_age_us, double(r.overrun), double(r.board_time_us), double(r.seq)})
    *v++ = x;
  for (int i = 0; i < signalCount(); ++i) *v++ = r.signal[i];
}

void LogWriter::drain() {
  RowSink* const sink = sink_.load(std::memory_order_acquire);
  LogRow r;
  while (ring_.pop(r)) {
    if (file_ != nullptr || sink != nullptr) values(r, scratch_.data());
    if (file_ != nullptr) {
      // %.17g: every double reads back bit for bit (the record is compared with its sources)
      for (std::size_t i = 0; i < scratch_.size(); ++i) std::fprintf(file_, i ? ",%.17g" : "%.17g", scratch_[i]);
      std::fputc('\n', file_);
    }
    if (sink != nullptr) sink->row(written_.load(std::memory_order_relaxed), scratch_.data(), scratch_.size());
    written_.fetch_add(1, std::memory_order_relaxed);
  }
  if (sink != nullptr) sink->flush();
}

void LogWriter::threadMain() {
  leaveRealTime();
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
