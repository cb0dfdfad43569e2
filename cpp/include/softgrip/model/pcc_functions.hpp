// The functions of one segment's bending angle q that PCC kinematics is made of, with their
// first and second derivatives, accurate for every q including 0, |q| << 1 and q < 0.
//
//   sinc   = sin q / q            cosc   = (1 - cos q) / q      (tip,  docs/conventions.md section 3)
//   comx   = (q - sin q) / q^2    comy   = (1 - cos q) / q^2    (centre of mass of the arc)
//
// The closed forms lose digits to cancellation as q -> 0 (the second derivative of comx goes
// like eps/q^3), so below kSeriesThreshold they are replaced by their Taylor series.
#pragma once

namespace softgrip {

/// Value, first and second derivative of one scalar function of q.
struct Jet {
  double v = 0.0, d1 = 0.0, d2 = 0.0;
};

/// All PCC functions of one bending angle, and sin q, cos q: the turn of the frame of the
/// segments beyond (so that a chain's frames cost no sin or cos of their own).
struct PccFunctions {
  Jet sinc, cosc, comx, comy;
  double sin_q = 0.0, cos_q = 1.0;
};

/// |q| below which the Taylor series are used. At 0.3 rad the series (to q^16) is exact to
/// rounding and the closed forms have lost less than 1e-12 relative.
constexpr double kSeriesThreshold = 0.3;

/// Evaluate every PCC function of q (rad). Exact at q = 0; odd/even symmetry holds exactly.
PccFunctions pccFunctions(double q) noexcept;

}  // namespace softgrip
