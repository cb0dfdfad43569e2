// A simulated run as the record of core/record_schema.hpp: the closed-loop and grasp
// simulators' matrices laid out in the columns softgrip-rig writes (plus the truth only a
// simulator has), so that the bindings hand Python one table whose column names are the
// rig's, and a simulated run and a rig log read into the same softgrip.record.Record.
#pragma once

#include <string>
#include <vector>

#include "softgrip/control/closed_loop.hpp"
#include "softgrip/control/grasp_loop.hpp"
#include "softgrip/core/record_schema.hpp"

namespace softgrip {

struct RunRecord {
  record::Layout layout;
  std::vector<record::Column> columns;
  Eigen::MatrixXd data;  ///< T x columns.size(), row k = period k
};

namespace detail {
// Fills the record's columns block by block, in the order of record::columns().
class RecordFiller {
 public:
  explicit RecordFiller(RunRecord& r, Eigen::Index rows) : r_(r) {
    r_.columns = record::columns(r_.layout);
    r_.data.resize(rows, Eigen::Index(r_.columns.size()));
  }
  template <class M>
  void block(const M& m) {
    if (m.rows() != r_.data.rows() || next_ + m.cols() > r_.data.cols())
      throw std::logic_error("run record: a block of " + std::to_string(m.rows()) + " x " + std::to_string(m.cols()) +
                             " at column " + std::to_string(next_) + " of a " + std::to_string(r_.data.rows()) +
                             " x " + std::to_string(r_.data.cols()) + " record");
    r_.data.middleCols(next_, m.cols()) = m.template cast<double>();
    next_ += m.cols();
  }
  void done() const {
    if (next_ != r_.data.cols())
      throw std::logic_error("run record: " + std::to_string(next_) + " columns filled of " +
                             std::to_string(r_.data.cols()));
  }

 private:
  RunRecord& r_;
  Eigen::Index next_ = 0;
};
/// (x1, y1, x2, y2, ...) per row -> the record's x_f1 .. x_fF, y_f1 .. y_fF.
inline Eigen::MatrixXd xThenY(const Eigen::MatrixXd& xy) {
  const Eigen::Index F = xy.cols() / 2;
  Eigen::MatrixXd out(xy.rows(), xy.cols());
  for (Eigen::Index k = 0; k < F; ++k) {
    out.col(k) = xy.col(2 * k);
    out.col(F + k) = xy.col(2 * k + 1);
  }
  return out;
}
}  // namespace detail

namespace detail {
// The record's blocks in record::columns() order: the common columns, then the object's when
// the run had one.
inline RunRecord recordOf(const ClosedLoopLog& log, unsigned groups, const GraspLog* grasp) {
  RunRecord r;
  const Eigen::Index T = log.t.size();
  r.layout.fingers = log.fingers;
  r.layout.segments = static_cast<int>(log.q.cols()) / log.fingers;
  r.layout.space = log.space;
  r.layout.groups = groups;
  r.layout.signals = log.signal_names;
  RecordFiller f(r, T);
  f.block(log.t);
  f.block(log.q_meas);
  f.block(log.p_meas);
  f.block(log.p_cmd);
  f.block(log.reference);
  f.block(log.fault);
  if (groups & record::kTipSample) {  // tip_t, tip_x, tip_y, tip_valid, tip_seq per finger; 0 where invalid, as the rig
    Eigen::MatrixXd tip = log.measurement;
    const Eigen::Index F = tip.cols() / 5;
    for (Eigen::Index k = 0; k < T; ++k)
      for (Eigen::Index i = 0; i < F; ++i)
        if (tip(k, 3 * F + i) == 0.0) tip(k, F + i) = tip(k, 2 * F + i) = 0.0;
    f.block(tip);
  }
  f.block(log.q);
  f.block(log.dq);
  f.block(log.p_chamber);
  f.block(xThenY(log.tip));
  f.block(xThenY(log.tip_force));
  if (grasp) {
    for (const auto* m : {&grasp->object, &grasp->object_velocity, &grasp->normal_force, &grasp->tangential_force,
                          &grasp->slip})
      f.block(*m);
    f.block(grasp->in_contact);
  }
  if (groups & record::kAnalysis) f.block(log.analysis);
  f.block(log.signals);
  f.done();
  return r;
}
}  // namespace detail

/// The closed-loop simulator's log as a record of one finger or a hand of log.fingers
/// (joint or fingertip space, with the truth, the tip force, the camera tip when the rig had
/// one, the analysis when logged).
inline RunRecord toRecord(const ClosedLoopLog& log) {
  return detail::recordOf(log,
                          record::kTruth | record::kTipForce | (log.measurement.cols() > 0 ? record::kTipSample : 0u) |
                              (log.analysis.size() > 0 ? record::kAnalysis : 0u),
                          nullptr);
}

/// The grasp simulator's log as a record of two fingers of two segments (gripper space, with
/// the fingers' truth, their tip forces, the object's truth, and both cameras' tips when the
/// rig had them).
inline RunRecord toRecord(const GraspLog& log) {
  return detail::recordOf(
      log, record::kTruth | record::kTipForce | record::kObject | (log.measurement.cols() > 0 ? record::kTipSample : 0u),
      &log);
}

}  // namespace softgrip
