#include "softgrip/io/calibration.hpp"

#include <stdexcept>

namespace softgrip::io {

std::uint16_t SensorChannel::toCounts(double value, std::uint16_t max_counts) const {
  double c = std::round(offset_counts + value / per_count);
  if (!(c > 0.0)) c = 0.0;  // also catches NaN
  if (c > max_counts) c = max_counts;
  return static_cast<std::uint16_t>(c);
}

std::uint16_t ValveChannel::toCounts(double bar) const {
  double c = std::round(counts_at_zero + bar * counts_per_bar);
  if (!(c > 0.0)) c = 0.0;
  if (c > max_counts) c = max_counts;
  return static_cast<std::uint16_t>(c);
}

namespace {
[[noreturn]] void bad(const std::string& key, const std::string& why) {
  throw std::invalid_argument(key + ": " + why);
}
void checkChannel(int ch, const std::string& key) {
  if (ch < 0 || ch >= kMaxChannels) bad(key, "must be a channel index in 0.." + std::to_string(kMaxChannels - 1));
}
void checkSensor(const SensorChannel& c, const std::string& key, const char* unit) {
  checkChannel(c.channel, key + "_channel");
  if (!std::isfinite(c.offset_counts)) bad(key + ".offset_counts", "must be finite");
  if (!std::isfinite(c.per_count) || c.per_count == 0.0)
    bad(key + "." + unit + "_per_count", "must be finite and non-zero");
  if (std::isnan(c.min) || std::isnan(c.max) || !(c.min < c.max))
    bad(key + ".min_" + unit, "the range [min_" + std::string(unit) + ", max_" + unit + "] must be non-empty");
}
}  // namespace

void validate(const SegmentCalibration& s, const std::string& prefix) {
  checkSensor(s.flex, prefix + ".flex", "rad");
  checkSensor(s.pressure, prefix + ".pressure", "bar");
  checkChannel(s.valve.channel, prefix + ".valve_channel");
  if (!std::isfinite(s.valve.counts_at_zero) || s.valve.counts_at_zero < 0)
    bad(prefix + ".valve.counts_at_zero", "must be finite and >= 0");
  if (!std::isfinite(s.valve.counts_per_bar) || s.valve.counts_per_bar <= 0)
    bad(prefix + ".valve.counts_per_bar", "must be finite and > 0");
  if (s.valve.max_counts == 0) bad(prefix + ".valve.max_counts", "must be > 0");
  if (!std::isfinite(s.p_max_bar) || s.p_max_bar <= 0) bad(prefix + ".p_max_bar", "must be finite and > 0");
  if (s.valve.toCounts(s.p_max_bar) >= s.valve.max_counts &&
      s.valve.counts_at_zero + s.p_max_bar * s.valve.counts_per_bar > s.valve.max_counts)
    bad(prefix + ".p_max_bar", "exceeds what the valve can be commanded (valve.max_counts)");
  // A pressure the supervisor lets the controller command must not read as a sensor fault;
  // the margin above p_max up to pressure.max_bar is what overshoot and noise may use.
  if (s.p_max_bar >= s.pressure.max)
    bad(prefix + ".p_max_bar", "must be below pressure.max_bar (" + std::to_string(s.pressure.max) +
                                   " bar): a reading above max_bar is a SensorFault");
}

}  // namespace softgrip::io
