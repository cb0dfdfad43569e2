// Loop timing statistics without allocation in the loop: wake-up latencies (actual wake-up
// minus absolute deadline) go into a 1 us histogram up to 20 ms, plus an exact maximum.
#pragma once

#include <array>
#include <cstdint>

namespace softgrip::rt {

class TimingStats {
 public:
  static constexpr int kBins = 20000;  ///< 1 us bins; latencies above go to the last bin

  void addLatency(std::int64_t ns) {
    if (ns < 0) ns = 0;
    const std::int64_t us = ns / 1000;
    ++hist_[us >= kBins ? kBins - 1 : static_cast<int>(us)];
    if (ns > max_ns_) max_ns_ = ns;
    ++count_;
  }
  void addOverrun() { ++overruns_; }

  std::int64_t count() const { return count_; }
  std::int64_t overruns() const { return overruns_; }
  std::int64_t maxNs() const { return max_ns_; }
  /// Latency quantile q in [0, 1], resolution 1 us (upper edge of the bin) [ns].
  std::int64_t quantileNs(double q) const {
    if (count_ == 0) return 0;
    const std::int64_t rank = static_cast<std::int64_t>(q * static_cast<double>(count_ - 1));
    std::int64_t seen = 0;
    for (int i = 0; i < kBins; ++i) {
      seen += hist_[i];
      if (seen > rank) return (static_cast<std::int64_t>(i) + 1) * 1000;
    }
    return max_ns_;
  }

 private:
  std::array<std::int64_t, kBins> hist_{};
  std::int64_t count_ = 0, overruns_ = 0, max_ns_ = 0;
};

}  // namespace softgrip::rt
