#pragma once
/// \file
/// \brief Device-callable math functions that build on Kokkos 3.4, 4.x and 5.x, and a few small
/// helpers (min, max, swap, square) the project writes itself (see shared/design/KOKKOS.md).

#include <cstdint>

#include <Kokkos_Core.hpp>

namespace oredem::math {

#if KOKKOS_VERSION >= 30600
#define OREDEM_KOKKOS_MATH_NS Kokkos
#else
#define OREDEM_KOKKOS_MATH_NS Kokkos::Experimental
#endif

using OREDEM_KOKKOS_MATH_NS::acos;
using OREDEM_KOKKOS_MATH_NS::atan2;
using OREDEM_KOKKOS_MATH_NS::cbrt;
using OREDEM_KOKKOS_MATH_NS::cos;
using OREDEM_KOKKOS_MATH_NS::erf;
using OREDEM_KOKKOS_MATH_NS::erfc;
using OREDEM_KOKKOS_MATH_NS::exp;
using OREDEM_KOKKOS_MATH_NS::expm1;
using OREDEM_KOKKOS_MATH_NS::fabs;
using OREDEM_KOKKOS_MATH_NS::floor;
using OREDEM_KOKKOS_MATH_NS::lgamma;
using OREDEM_KOKKOS_MATH_NS::log;
using OREDEM_KOKKOS_MATH_NS::log1p;
using OREDEM_KOKKOS_MATH_NS::pow;
using OREDEM_KOKKOS_MATH_NS::sin;
using OREDEM_KOKKOS_MATH_NS::sqrt;

#undef OREDEM_KOKKOS_MATH_NS

/// \brief The smaller of two values (Kokkos 3.4 has no device-callable min).
template <class T>
KOKKOS_INLINE_FUNCTION constexpr T min(T a, T b) { return b < a ? b : a; }

/// \brief The larger of two values.
template <class T>
KOKKOS_INLINE_FUNCTION constexpr T max(T a, T b) { return a < b ? b : a; }

/// \brief Exchanges two values.
template <class T>
KOKKOS_INLINE_FUNCTION void swap(T& a, T& b) {
  T t = a;
  a = b;
  b = t;
}

/// \brief x * x.
template <class T>
KOKKOS_INLINE_FUNCTION constexpr T square(T x) { return x * x; }

/// \brief Asks a CPU to bring the cache lines of the \p bytes from \p p in for a read soon to
/// come (a hint: no effect on the results); nothing on a GPU, whose threads hide their loads'
/// latency by their number.
KOKKOS_INLINE_FUNCTION void prefetch(const void* p, int bytes = 1) {
#if defined(__GNUC__) && !defined(__CUDA_ARCH__) && !defined(__HIP_DEVICE_COMPILE__)
  constexpr std::uintptr_t line = 64;
  const std::uintptr_t first = reinterpret_cast<std::uintptr_t>(p);
  for (std::uintptr_t a = first & ~(line - 1); a < first + bytes; a += line) __builtin_prefetch(reinterpret_cast<const void*>(a));
#else
  (void)p;
  (void)bytes;
#endif
}

/// \brief True for a finite number (neither NaN nor infinite); works without std::isfinite on device.
KOKKOS_INLINE_FUNCTION bool is_finite(double x) { return x - x == 0.0; }

/// \brief pi in double precision (no Kokkos::numbers on 3.4).
inline constexpr double pi = 3.14159265358979323846264338327950288;

}  // namespace oredem::math
