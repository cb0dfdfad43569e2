// What the one-period tests share: the board's calibration of a segment, the stepped host
// clock's start, and the comparison of a rig record (as written) with a simulator's record.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "../rt/record_csv.hpp"
#include "softgrip/control/run_record.hpp"
#include "softgrip/io/calibration.hpp"
#include "softgrip/io/transport.hpp"
#include "softgrip/rt/loop_clock.hpp"

namespace softgrip::test {

inline constexpr std::int64_t kOnePeriodStart = 1'000'000'000, kOnePeriodNs = 1'000'000;

/// A segment on board channel `ch`: 12-bit flex and pressure readings, valve counts per bar.
inline io::SegmentCalibration segmentOnChannel(int ch) {
  io::SegmentCalibration s;
  s.flex = {ch, 2048, 0.001, -1.0, 3.0};
  s.pressure = {ch, 400, 0.001, -0.3, 3.5};
  s.valve = {ch, 0, 1365, 4095};
  s.p_max_bar = 2.0;
  return s;
}

/// A simulated plant as a board, in-process, on the stepped host clock: frame k (the rig after
/// k periods) is due 0.3 ms after host deadline k; a valve command is applied at once and acts
/// from the next advance. `Rig` is any plant with measurement(), setCommand(Vec<N>) and
/// advance() (a virtual rig, the gripper rig, a hand rig); segment i is on seg[i]'s channels.
/// Every command it receives is kept, per board channel.
template <class Rig, int N>
class SteppedBoard final : public io::Transport {
 public:
  SteppedBoard(rt::SteppedClock& clock, Rig& rig, std::vector<io::SegmentCalibration> seg,
               int channels = io::kDefaultChannels)
      : clock_(clock), rig_(rig), seg_(std::move(seg)), channels_(channels), p_(Vec<N>::Zero(int(seg_.size()))) {}
  bool send(const io::Message& m) override {
    if (std::holds_alternative<io::Hello>(m.payload)) hello_ = true;
    if (const auto* v = std::get_if<io::ValveCommand>(&m.payload)) {
      for (std::size_t i = 0; i < seg_.size(); ++i) p_[Eigen::Index(i)] = seg_[i].valve.toBar(v->valve[seg_[i].valve.channel]);
      if (!vented_) rig_.setCommand(p_);
      commands.emplace_back(v->valve.begin(), v->valve.begin() + channels_);
    }
    if (std::holds_alternative<io::Vent>(m.payload)) vented_ = true;
    return true;
  }
  io::RecvStatus receive(io::Message& out, std::chrono::nanoseconds timeout) override {
    if (hello_) {
      hello_ = false;
      io::HelloAck ack;
      ack.n_flex = ack.n_pressure = ack.n_valves = static_cast<std::uint8_t>(channels_);
      out = io::Message{seq_++, ack};
      return io::RecvStatus::Message;
    }
    const std::int64_t due = kOnePeriodStart + k_ * kOnePeriodNs + 300'000;
    if (clock_.nowNs() < due) {
      if (timeout.count() > 0) clock_.advance(timeout.count());
      return io::RecvStatus::Timeout;
    }
    if (k_ > 0) rig_.advance();
    io::SensorFrame f;
    f.channels = static_cast<std::uint8_t>(channels_);
    f.board_time_us = static_cast<std::uint32_t>(k_ * 1000);
    const auto& m = rig_.measurement();
    for (std::size_t i = 0; i < seg_.size(); ++i) {
      f.flex[seg_[i].flex.channel] = seg_[i].flex.toCounts(m.q[Eigen::Index(i)]);
      f.pressure[seg_[i].pressure.channel] = seg_[i].pressure.toCounts(m.p[Eigen::Index(i)]);
    }
    ++k_;
    out = io::Message{seq_++, f};
    return io::RecvStatus::Message;
  }
  io::LinkStats stats() const override { return {}; }
  std::string describe() const override { return "stepped board"; }
  std::vector<std::vector<std::uint16_t>> commands;  ///< per command, board channel order

 private:
  rt::SteppedClock& clock_;
  Rig& rig_;
  std::vector<io::SegmentCalibration> seg_;
  int channels_;
  Vec<N> p_;
  std::int64_t k_ = 0;
  std::uint16_t seq_ = 0;
  bool hello_ = false, vented_ = false;
};

/// Every column the two records both have (time aside: the rig's is host time since the loop
/// started, the simulator's the plant's) must agree bit for bit over `periods` rows; returns
/// how many columns were compared (-1 after the first difference, which it reports).
inline int compareCommonColumns(const RecordCsv& rig, const RunRecord& sim, int periods) {
  if (rig.rows.size() < static_cast<std::size_t>(periods)) {
    ADD_FAILURE() << "the rig record has " << rig.rows.size() << " rows, fewer than " << periods;
    return -1;
  }
  int common = 0;
  for (std::size_t c = 0; c < sim.columns.size(); ++c) {
    const std::string& name = sim.columns[c].name;
    if (name == "t" || rig.col(name) == rig.names.size()) continue;
    ++common;
    for (int k = 0; k < periods; ++k)
      if (rig.value(std::size_t(k), name) != sim.data(k, Eigen::Index(c))) {
        ADD_FAILURE() << name << " differs at period " << k << ": " << rig.value(std::size_t(k), name) << " vs "
                      << sim.data(k, Eigen::Index(c));
        return -1;
      }
  }
  return common;
}

}  // namespace softgrip::test
