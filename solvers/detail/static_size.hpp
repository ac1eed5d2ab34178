#pragma once
// with_static_size<S...>(n, f): calls f(std::integral_constant<int, n>{}) when n is one of S, else
// f(std::integral_constant<int, 0>{}) (0: the size is only known at run time). The small kernels
// of the SDRE loop (n = 4 states, a 10 x 10 Kronecker system) are written once as templates on
// that constant, `const int n = kN > 0 ? kN : runtime_n;`, so the common sizes get unrolled,
// vectorised loops and every other size the same code with run-time bounds: one algorithm, not a
// second copy of it.
#include <type_traits>

namespace sdre::detail {

template <int... Sizes, class F>
void with_static_size(int n, F&& f) {
  const bool matched =
      ((n == Sizes ? (f(std::integral_constant<int, Sizes>{}), true) : false) || ...);
  if (!matched) f(std::integral_constant<int, 0>{});
}

}  // namespace sdre::detail
