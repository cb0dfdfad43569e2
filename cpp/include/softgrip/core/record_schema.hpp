// The record of a run (docs/conventions.md section 5): one row per control period, the same
// columns whoever writes it - the rig's LogWriter, the closed-loop and grasp simulators (through
// the bindings), the sweep. This file is the one place that says which columns a run of K
// fingers of n segments has, in which order and in which unit; writers fill rows in this order
// and softgrip.record reads them back by the same rule.
//
// Names: a per-segment quantity is `<base>_<i>` for one finger (q_1, q_2: the single-finger
// logs of schema v0 keep their names) and `<base>_f<k>_s<i>` for K > 1 (q_f2_s1: finger 2,
// segment 1); a per-finger quantity is `<base>` for one finger and `<base>_f<k>` for K > 1.
// Segments are finger-major (finger 1's segments first), as the board's channels.
#pragma once

#include <cctype>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace softgrip::record {

/// Bumped when a column changes meaning, name or order (the reader refuses newer versions).
inline constexpr int kSchemaVersion = 1;
/// The most segments a record carries (K * n): the protocol's board channels times four.
inline constexpr int kMaxSegments = 16;
/// The most controller signals a record carries (the shaped-locked gripper controller has 52).
inline constexpr int kMaxSignals = 64;

/// What the run follows: nothing (an open-loop excitation), bending angles, one fingertip
/// position, or the two-finger gripper's locked and shaped references.
enum class Space { None, Joint, Tip, Gripper };

/// Optional column groups, after the mandatory ones, in this order.
enum Group : unsigned {
  kTipSample = 1u << 0,  ///< the camera tip the controller saw, per finger
  kRigTiming = 1u << 1,  ///< the rig loop's timing and frame bookkeeping
  kTruth = 1u << 2,      ///< the simulator's true state (never on a real rig)
  kObject = 1u << 3,     ///< the grasp simulator's held object and contacts
  kAnalysis = 1u << 4,   ///< a quantity computed from the truth for analysis (lyapunov)
  kTipForce = 1u << 5,   ///< the simulator's external tip force, per finger
};

/// The groups' names in a header's `# groups =` line, in column order.
inline constexpr std::pair<unsigned, const char*> kGroupNames[] = {
    {kTipSample, "tip_sample"}, {kRigTiming, "rig_timing"}, {kTruth, "truth"},
    {kTipForce, "tip_force"},   {kObject, "object"},        {kAnalysis, "analysis"}};

struct Layout {
  int fingers = 1;
  int segments = 2;  ///< per finger
  Space space = Space::Joint;
  unsigned groups = 0;
  std::vector<std::string> signals;  ///< the controller's SignalSet names, raw
};

struct Column {
  std::string name, unit;
};

inline const char* spaceKey(Space s) {
  switch (s) {
    case Space::None: return "none";
    case Space::Joint: return "joint";
    case Space::Tip: return "tip";
    case Space::Gripper: return "gripper";
  }
  return "?";
}

/// `base` of segment i (1-based) of finger k (1-based) in a run of `fingers` fingers.
inline std::string segmentColumn(const std::string& base, int fingers, int k, int i) {
  return fingers == 1 ? base + "_" + std::to_string(i)
                      : base + "_f" + std::to_string(k) + "_s" + std::to_string(i);
}
/// `base` of finger k (1-based) in a run of `fingers` fingers.
inline std::string fingerColumn(const std::string& base, int fingers, int k) {
  return fingers == 1 ? base : base + "_f" + std::to_string(k);
}

/// Column of a controller signal: `ctrl_` + the name with every character outside [A-Za-z0-9_]
/// replaced by '_' (plain CSV, never a fixed column); an empty name is `ctrl_signal_<i>`.
inline std::string signalColumn(const std::string& name, int index) {
  std::string c = "ctrl_";
  if (name.empty()) c += "signal_" + std::to_string(index + 1);
  for (const char ch : name) c += std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' ? ch : '_';
  return c;
}

/// The signals' columns. @throw std::invalid_argument for more than kMaxSignals names or two
/// names that give the same column.
inline std::vector<std::string> signalColumns(const std::vector<std::string>& names) {
  if (names.size() > static_cast<std::size_t>(kMaxSignals))
    throw std::invalid_argument("the controller has " + std::to_string(names.size()) +
                                " signals; a record carries at most " + std::to_string(kMaxSignals) +
                                " (record::kMaxSignals)");
  std::vector<std::string> cols;
  for (std::size_t i = 0; i < names.size(); ++i) {
    std::string c = signalColumn(names[i], static_cast<int>(i));
    for (std::size_t j = 0; j < cols.size(); ++j)
      if (cols[j] == c)
        throw std::invalid_argument("controller signals " + std::to_string(j + 1) + " ('" + names[j] + "') and " +
                                    std::to_string(i + 1) + " ('" + names[i] + "') both give the column " + c);
    cols.push_back(std::move(c));
  }
  return cols;
}

inline std::vector<std::string> columnNames(const std::vector<Column>& cols) {
  std::vector<std::string> out;
  for (const Column& c : cols) out.push_back(c.name);
  return out;
}

namespace detail {
inline void perSegment(std::vector<Column>& out, const Layout& l, const char* base, const char* unit) {
  for (int k = 1; k <= l.fingers; ++k)
    for (int i = 1; i <= l.segments; ++i) out.push_back({segmentColumn(base, l.fingers, k, i), unit});
}
inline void perFinger(std::vector<Column>& out, const Layout& l, const char* base, const char* unit) {
  for (int k = 1; k <= l.fingers; ++k) out.push_back({fingerColumn(base, l.fingers, k), unit});
}
}  // namespace detail

/// The reference's columns (the order ReferenceTraits::write fills them in): joint qd, dqd, ddqd
/// per segment; tip xd_x, xd_y, dxd_x, dxd_y, ddxd_x, ddxd_y (finger base frame); gripper the
/// locked x_L and shaped x_E with their rates (gripper frame).
inline std::vector<Column> referenceColumns(Space s, int fingers, int segments) {
  std::vector<Column> out;
  const Layout l{fingers, segments, s, 0, {}};
  if (s == Space::Joint) {
    detail::perSegment(out, l, "qd", "rad");
    detail::perSegment(out, l, "dqd", "rad/s");
    detail::perSegment(out, l, "ddqd", "rad/s^2");
  } else if (s == Space::Tip) {
    const char* units[] = {"m", "m/s", "m/s^2"};
    const char* bases[] = {"xd", "dxd", "ddxd"};
    for (int d = 0; d < 3; ++d)
      for (const char* axis : {"_x", "_y"}) out.push_back({std::string(bases[d]) + axis, units[d]});
  } else if (s == Space::Gripper) {
    const char* units[] = {"m", "m/s", "m/s^2"};
    for (const char* sys : {"L", "E"})
      for (int d = 0; d < 3; ++d)
        for (const char* axis : {"x", "y"})
          out.push_back({std::string(d == 0 ? "" : d == 1 ? "d" : "dd") + axis + sys + "_ref", units[d]});
  }
  return out;
}

/// Number of reference values of a space (for fixed-size rows).
inline int referenceCount(Space s, int fingers, int segments) {
  return s == Space::Joint ? 3 * fingers * segments : s == Space::Tip ? 6 : s == Space::Gripper ? 12 : 0;
}

/// The columns of a run, in file order. @throw std::invalid_argument for a layout no record
/// holds (K or n < 1, K * n > kMaxSegments, a fingertip run of more than one finger, a gripper
/// of other than two fingers, signals signalColumns() refuses).
inline std::vector<Column> columns(const Layout& l) {
  if (l.fingers < 1 || l.segments < 1 || l.fingers * l.segments > kMaxSegments)
    throw std::invalid_argument("record: " + std::to_string(l.fingers) + " fingers of " + std::to_string(l.segments) +
                                " segments; a record holds 1 <= K * n <= " + std::to_string(kMaxSegments));
  if (l.space == Space::Tip && l.fingers != 1)
    throw std::invalid_argument("record: a fingertip reference is one finger's, not " + std::to_string(l.fingers));
  if (l.space == Space::Gripper && l.fingers != 2)
    throw std::invalid_argument("record: a gripper reference is two fingers', not " + std::to_string(l.fingers));
  using detail::perFinger;
  using detail::perSegment;
  std::vector<Column> out{{"t", "s"}};
  perSegment(out, l, "q", "rad");
  perSegment(out, l, "p", "bar");
  perSegment(out, l, "p_cmd", "bar");
  for (Column& c : referenceColumns(l.space, l.fingers, l.segments)) out.push_back(std::move(c));
  out.push_back({"fault", "1"});  // ControllerFault as an integer, 0 = none
  if (l.groups & kTipSample) {
    perFinger(out, l, "tip_t", "s");
    perFinger(out, l, "tip_x", "m");
    perFinger(out, l, "tip_y", "m");
    perFinger(out, l, "tip_valid", "1");
    perFinger(out, l, "tip_seq", "1");
  }
  if (l.groups & kRigTiming)
    for (const char* c : {"latency_us", "exec_us", "frame_age_us", "overrun", "board_time_us", "seq"})
      out.push_back({c, c[0] == 'o' || c[0] == 's' ? "1" : "us"});
  if (l.groups & kTruth) {
    perSegment(out, l, "q_true", "rad");
    perSegment(out, l, "dq_true", "rad/s");
    perSegment(out, l, "p_chamber", "bar");
    perFinger(out, l, "x_tip", "m");
    perFinger(out, l, "y_tip", "m");
  }
  if (l.groups & kTipForce) {
    perFinger(out, l, "fx", "N");
    perFinger(out, l, "fy", "N");
  }
  if (l.groups & kObject) {
    for (const char* c : {"object_x", "object_y"}) out.push_back({c, "m"});
    out.push_back({"object_angle", "rad"});
    for (const char* c : {"object_dx", "object_dy"}) out.push_back({c, "m/s"});
    out.push_back({"object_dangle", "rad/s"});
    for (const char* base : {"normal_force", "tangential_force", "slip", "in_contact"})
      for (int c = 1; c <= 2; ++c)
        out.push_back({std::string(base) + "_c" + std::to_string(c), base[0] == 's' ? "m" : base[0] == 'i' ? "1" : "N"});
  }
  if (l.groups & kAnalysis) out.push_back({"lyapunov", "1"});
  for (std::string& c : signalColumns(l.signals)) out.push_back({std::move(c), "1"});
  return out;
}

/// Index of the first column of each mandatory block (the writers fill rows by these).
struct Offsets {
  int q, p, p_cmd, reference, fault, end;
};
inline Offsets offsets(const Layout& l) {
  const int s = l.fingers * l.segments;
  const int r = referenceCount(l.space, l.fingers, l.segments);
  return {1, 1 + s, 1 + 2 * s, 1 + 3 * s, 1 + 3 * s + r, 2 + 3 * s + r};
}

}  // namespace softgrip::record
