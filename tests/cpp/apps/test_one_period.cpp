// One control period for every runner: softgrip-rig's RigLoop (over the wire protocol, with
// admission, calibration counts, supervisor and valve counts) and the closed-loop simulator
// given the rig's signal path (what --offline runs) step the same controller, on the same
// virtual rig and seed, with the same inputs and produce the same commands - to the last bit.
// The simulator's signal path is apps::rigSignalPath, the one softgrip-rig --offline runs.
// The board here is the virtual rig behind the protocol in-process, on a stepped host clock,
// so the comparison is exact; a difference anywhere in the signal path (a reading not
// quantised the same way, a slope limit on another dt, a reference at another time) shows.
#include <gtest/gtest.h>

#include <atomic>
#include <vector>

#include "one_period_fixture.hpp"
#include "rig_setup.hpp"
#include "softgrip/control/adaptive_gain_presets.hpp"
#include "softgrip/control/adaptive_sliding_controller.hpp"
#include "softgrip/control/closed_loop.hpp"
#include "softgrip/control/run_record.hpp"
#include "softgrip/control/reference.hpp"
#include "softgrip/io/transport.hpp"
#include "softgrip/plant/virtual_rig.hpp"
#include "softgrip/rt/rig_loop.hpp"
#include "softgrip/rt/supervisor.hpp"

using namespace softgrip;

namespace {

constexpr std::int64_t kStart = test::kOnePeriodStart, kPeriod = test::kOnePeriodNs;
io::SegmentCalibration segment(int ch) { return test::segmentOnChannel(ch); }

// Forwards to the controller under test and records everything it is handed and returns.
class Recorder final : public ControllerT<2> {
 public:
  explicit Recorder(ControllerT<2>& inner) : inner_(inner) { rows.reserve(8192); }
  struct Row {
    double dt, t, q0, q1, p0, p1, u0, u1;
    bool operator==(const Row& o) const {
      return dt == o.dt && t == o.t && q0 == o.q0 && q1 == o.q1 && p0 == o.p0 && p1 == o.p1 && u0 == o.u0 &&
             u1 == o.u1;
    }
  };
  void reset(const MeasurementT<2>& m) override { inner_.reset(m); }
  const Vec<2>& step(double dt, const MeasurementT<2>& m, const ReferenceT<2>& r) override {
    const Vec<2>& u = inner_.step(dt, m, r);
    rows.push_back({dt, m.t, m.q[0], m.q[1], m.p[0], m.p[1], u[0], u[1]});
    return u;
  }
  ControllerFault fault() const override { return inner_.fault(); }
  std::string name() const override { return inner_.name(); }
  const SignalSet& signals() const override { return inner_.signals(); }
  int n() const override { return 2; }
  std::vector<Row> rows;

 private:
  ControllerT<2>& inner_;
};

VirtualRigConfig rigConfig() {
  VirtualRigConfig c;
  c.seed = 7;
  c.p_max = 2.0;
  return c;
}

}  // namespace

TEST(OnePeriod, RigLoopAndSimulatorGiveTheSameCommandsToTheLastBit) {
  const io::SegmentCalibration seg[2] = {segment(0), segment(1)};
  const FingerModel2 estimate = FingerModel2::thesis();
  const SinusoidReference2 ref(Vec2(0.8, 0.8), Vec2(0.4, 0.4), Vec2(2.0, 2.0), Vec2(0.0, 1.57));
  constexpr int kPeriods = 3000;

  // 1. softgrip-rig's loop over the protocol, against the virtual rig as a board
  VirtualRig2 rig_a(FingerModel2::thesis(), rigConfig());
  rig_a.reset(Vec2::Zero());
  AdaptiveSlidingController2 ctrl_a(estimate, adaptiveGainsPreset<2>("normalised", estimate));
  Recorder rec_a(ctrl_a);
  rt::SteppedClock clock(kStart - 2 * kPeriod);
  test::SteppedBoard<VirtualRig2, 2> board(clock, rig_a, {seg[0], seg[1]});
  rt::RigLoopConfig cfg;
  cfg.segment[0] = seg[0];
  cfg.segment[1] = seg[1];
  const std::string log_path = ::testing::TempDir() + "one_period_rig.csv";
  rt::LogWriter log(log_path, rec_a.signals().names());
  rt::RigLoop loop(board, cfg, log, &clock);
  std::atomic<bool> stop{false};
  loop.run(rec_a, [&ref](double t, ReferenceT<2>& r) { ref.evaluate(t, r); }, kPeriods * 1e-3 + 0.01, stop);
  ASSERT_EQ(loop.summary().fault, rt::Fault::None) << loop.summary().fault_message;

  // 2. the closed-loop simulator with the rig's signal path (softgrip-rig --offline)
  VirtualRig2 rig_b(FingerModel2::thesis(), rigConfig());
  AdaptiveSlidingController2 ctrl_b(estimate, adaptiveGainsPreset<2>("normalised", estimate));
  Recorder rec_b(ctrl_b);
  rt::Supervisor sup(seg, cfg.rate_limit_bar_per_s);
  const ClosedLoopOptionsT<2> path = apps::rigSignalPath(seg, sup);  // what --offline runs
  const ClosedLoopLog sim = simulateClosedLoop<2>(rig_b, rec_b, ref, kPeriods * 1e-3, Vec2::Zero(), path);

  ASSERT_GE(rec_a.rows.size(), static_cast<std::size_t>(kPeriods));
  ASSERT_EQ(rec_b.rows.size(), static_cast<std::size_t>(kPeriods));
  for (int k = 0; k < kPeriods; ++k)
    ASSERT_TRUE(rec_a.rows[k] == rec_b.rows[k]) << "controller inputs or outputs differ at period " << k;
  for (int k = 0; k < kPeriods; ++k)
    for (int i = 0; i < 2; ++i)
      ASSERT_EQ(board.commands[k][i], seg[i].valve.toCounts(sim.p_cmd(k, i))) << "command " << k << ", " << i;
  // not a trivial run: the finger moved and the supervisor's slope limit bound at the start
  EXPECT_GT(sim.q.col(0).maxCoeff(), 0.9);
  EXPECT_LT(sim.p_cmd(5, 0), rec_b.rows[5].u0);

  // 3. their records: the rig's file (as written, read back as text) and the simulator's table
  // agree bit for bit in every column both have (time differs by design: the rig's is host
  // time since the loop started, the simulator's the plant's)
  log.close();
  const test::RecordCsv rig_rec = test::readRecordCsv(log_path);
  const int common = test::compareCommonColumns(rig_rec, toRecord(sim), kPeriods);
  // q, p, p_cmd (2 each), qd, dqd, ddqd (2 each), fault and the adaptive controller's 15 signals
  EXPECT_EQ(common, 6 + 6 + 1 + rec_a.signals().size());
}
