// One Python object, two C++ instantiations: a two-segment finger runs the fixed-size (N = 2)
// code, any other n the Dynamic instantiation of the same templates. The fixed size is kept
// because it is 1.5-3x faster per model evaluation (docs/benchmarks.md, "Bindings: one
// dispatch"). Every handle and every binding chooses between the two here, once.
#pragma once

#include <memory>
#include <stdexcept>
#include <type_traits>
#include <utility>

#include "softgrip/core/types.hpp"

namespace softgrip::py_bind {

/// The size a template is instantiated at, as a value: `[&](auto N) { T<N>(...); }`.
template <int N>
using SizeTag = std::integral_constant<int, N>;

/// fn(SizeTag<2>) when `two`, fn(SizeTag<Dynamic>) otherwise; both must return the same type.
template <class Fn>
decltype(auto) bySize(bool two, Fn&& fn) {
  if (two) return fn(SizeTag<2>{});
  return fn(SizeTag<Dynamic>{});
}

/// The object behind a Python handle: a T<2> for two segments or a T<Dynamic>, never both.
template <template <int> class T>
struct Sized {
  std::unique_ptr<T<2>> two;
  std::unique_ptr<T<Dynamic>> dyn;
  int n = 0;  ///< entries of its vectors (segments, or a hand's stacked segments)

  bool isTwo() const { return two != nullptr; }

  /// Stores make(SizeTag<N>) (a unique_ptr to a T<N> or a class derived from it) for N = 2
  /// when `fixed`, else for Dynamic.
  template <class Make>
  void build(bool fixed, int entries, Make&& make) {
    n = entries;
    if (fixed) two = make(SizeTag<2>{});
    else dyn = make(SizeTag<Dynamic>{});
  }
  /// The same for the concrete class Impl built from args (the same arguments at both sizes).
  template <template <int> class Impl, class... A>
  void emplace(int entries, const A&... args) {
    build(entries == 2, entries, [&](auto N) { return std::make_unique<Impl<N>>(args...); });
  }

  /// The object at size N (the caller has dispatched on isTwo()).
  template <int N>
  T<N>& at() const {
    if constexpr (N == 2) return *two;
    else return *dyn;
  }
  template <class Fn>
  decltype(auto) visit(Fn&& fn) { return two ? fn(*two) : fn(*dyn); }
  template <class Fn>
  decltype(auto) visit(Fn&& fn) const { return two ? fn(std::as_const(*two)) : fn(std::as_const(*dyn)); }
  /// fn(object, SizeTag<N>): for code that needs the size itself (to reach other handles' N).
  template <class Fn>
  decltype(auto) visitSized(Fn&& fn) const {
    return bySize(isTwo(), [&](auto N) -> decltype(auto) { return fn(at<N>(), N); });
  }
};

}  // namespace softgrip::py_bind
