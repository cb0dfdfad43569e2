#include "softgrip/model/finger_model.hpp"

#include <cmath>
#include <sstream>

namespace softgrip {
namespace {

template <class V>
void checkVector(const char* name, const V& v, int n, bool strictlyPositive) {
  if (v.size() != n) {
    std::ostringstream os;
    os << "FingerModel: " << name << " has " << v.size() << " entries, expected " << n
       << " (one per segment)";
    throw InvalidParameter(os.str());
  }
  for (int i = 0; i < n; ++i) {
    const double x = v[i];
    const bool bad = !std::isfinite(x) || (strictlyPositive ? !(x > 0.0) : !(x >= 0.0));
    if (bad) {
      std::ostringstream os;
      os << "FingerModel: " << name << "[" << i << "] = " << x << " must be finite and "
         << (strictlyPositive ? "> 0" : ">= 0");
      throw InvalidParameter(os.str());
    }
  }
}

}  // namespace

template <int N>
void FingerModelT<N>::validate() const {
  const int n = static_cast<int>(length.size());
  if (n < 1) throw InvalidParameter("FingerModel: a finger needs at least one segment");
  checkVector("length", length, n, true);
  checkVector("mass", mass, n, true);
  checkVector("stiffness", stiffness, n, false);
  checkVector("damping", damping, n, false);
  checkVector("alpha", alpha, n, false);
  if (!gravity.allFinite()) throw InvalidParameter("FingerModel: gravity must be finite");
}

template <int N>
FingerModelT<N> FingerModelT<N>::thesis() {
  Vec<N> L(2), mu(2), K(2), D(2), a(2);
  L << 0.067, 0.077;
  mu << 0.020, 0.0251;
  K << 0.068, 0.070;
  D << 0.0029, 0.0029;
  a << 0.076, 0.062;
  return FingerModelT<N>(L, mu, K, D, a, Vec2(0.0, 9.81));
}

template struct FingerModelT<2>;
template struct FingerModelT<Dynamic>;

}  // namespace softgrip
