#include "softgrip/model/pcc_functions.hpp"

#include <array>
#include <cmath>

namespace softgrip {
namespace {

constexpr int kTerms = 9;  // enough for |q| < 0.3: the last term is below 1e-20

// Coefficients of the series sum_k c_k x^k (x = q^2) of each function and its derivatives,
// built at compile time from the power series of sin and cos:
//   sin q / q        = sum_{k>=0} (-1)^k q^{2k} / (2k+1)!
//   (1 - cos q) / q  = sum_{k>=1} (-1)^{k+1} q^{2k-1} / (2k)!
//   (q - sin q)/q^2  = sum_{k>=1} (-1)^{k+1} q^{2k-1} / (2k+1)!
//   (1 - cos q)/q^2  = sum_{k>=1} (-1)^{k+1} q^{2k-2} / (2k)!
// A term a q^m has first derivative m a q^(m-1) and second m(m-1) a q^(m-2).
struct Series {
  // Each function is q^parity * sum_k c[k] x^k for the value, and likewise for derivatives.
  std::array<double, kTerms> v{}, d1{}, d2{};
  int pv = 0, pd1 = 0, pd2 = 0;  // leading power of q (0 or 1) in front of the sum in x
};

constexpr double factorial(int n) {
  double f = 1.0;
  for (int i = 2; i <= n; ++i) f *= i;
  return f;
}

// Build a series from terms a_j q^{m_j}, m_j = m0 + 2j, a_j = sign_j / fact_j.
// power(j) and coef(j) describe the terms; derivatives are taken term by term.
template <class Power, class Coef>
constexpr Series makeSeries(Power power, Coef coef) {
  Series s{};
  // Value: powers m0 + 2j. Parity of m0 gives the leading q factor.
  const int m0 = power(0);
  s.pv = m0 % 2;
  for (int j = 0; j < kTerms; ++j) s.v[j] = coef(j);
  // First derivative: m a q^(m-1); drop terms with m = 0.
  s.pd1 = (m0 + 1) % 2;
  for (int j = 0, idx = 0; j < kTerms + 1 && idx < kTerms; ++j) {
    const int m = power(j);
    if (m == 0) continue;
    s.d1[idx++] = m * coef(j);
  }
  s.pd2 = m0 % 2;
  for (int j = 0, idx = 0; j < kTerms + 2 && idx < kTerms; ++j) {
    const int m = power(j);
    if (m < 2) continue;
    s.d2[idx++] = m * (m - 1) * coef(j);
  }
  return s;
}

constexpr double sgn(int k) { return (k % 2 == 0) ? 1.0 : -1.0; }

constexpr Series kSinc = makeSeries([](int j) { return 2 * j; },
                                    [](int j) { return sgn(j) / factorial(2 * j + 1); });
constexpr Series kCosc = makeSeries([](int j) { return 2 * j + 1; },
                                    [](int j) { return sgn(j) / factorial(2 * j + 2); });
constexpr Series kComx = makeSeries([](int j) { return 2 * j + 1; },
                                    [](int j) { return sgn(j) / factorial(2 * j + 3); });
constexpr Series kComy = makeSeries([](int j) { return 2 * j; },
                                    [](int j) { return sgn(j) / factorial(2 * j + 2); });

inline double horner(const std::array<double, kTerms>& c, double x) {
  double acc = c[kTerms - 1];
  for (int k = kTerms - 2; k >= 0; --k) acc = acc * x + c[k];
  return acc;
}

inline Jet evalSeries(const Series& s, double q) {
  const double x = q * q;
  Jet j;
  j.v = horner(s.v, x) * (s.pv ? q : 1.0);
  j.d1 = horner(s.d1, x) * (s.pd1 ? q : 1.0);
  j.d2 = horner(s.d2, x) * (s.pd2 ? q : 1.0);
  return j;
}

}  // namespace

PccFunctions pccFunctions(double q) noexcept {
  PccFunctions f;
  if (std::abs(q) < kSeriesThreshold) {
    f.sinc = evalSeries(kSinc, q);
    f.cosc = evalSeries(kCosc, q);
    f.comx = evalSeries(kComx, q);
    f.comy = evalSeries(kComy, q);
    f.sin_q = q * f.sinc.v;        // to rounding: sinc is sin q / q to rounding
    f.cos_q = 1.0 - q * f.cosc.v;  // q cosc = 1 - cos q, no cancellation below 0.3 rad
    return f;
  }
  const double s = std::sin(q), c = std::cos(q);
  const double iq = 1.0 / q, iq2 = iq * iq, iq3 = iq2 * iq, iq4 = iq2 * iq2;
  const double omc = 1.0 - c, qms = q - s;
  f.sinc = {s * iq, (q * c - s) * iq2, (-q * q * s - 2.0 * q * c + 2.0 * s) * iq3};
  f.cosc = {omc * iq, (q * s - omc) * iq2, (q * q * c - 2.0 * q * s + 2.0 * omc) * iq3};
  f.comx = {qms * iq2, omc * iq2 - 2.0 * qms * iq3, s * iq2 - 4.0 * omc * iq3 + 6.0 * qms * iq4};
  f.comy = {omc * iq2, s * iq2 - 2.0 * omc * iq3, c * iq2 - 4.0 * s * iq3 + 6.0 * omc * iq4};
  f.sin_q = s;
  f.cos_q = c;
  return f;
}

}  // namespace softgrip
