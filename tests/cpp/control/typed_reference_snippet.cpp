// Compiled twice by typed_reference_check.cmake: with TIP_INTO_JOINT it hands a fingertip
// reference to a joint-space controller, which must not compile; without it the same code
// with a joint reference must compile (so that the failure is the type's, not a typo's).
#include "softgrip/control.hpp"

int main() {
  using namespace softgrip;
  PidController2 pid(Vec2(0.07, 0.07));
  MeasurementT<2> m;
  m.q = m.p = m.dq = Vec2::Zero();
#ifdef TIP_INTO_JOINT
  TipReference r;
#else
  JointReferenceT<2> r{Vec2::Zero(), Vec2::Zero(), Vec2::Zero()};
#endif
  pid.step(1e-3, m, r);
  return 0;
}
