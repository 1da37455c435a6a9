#pragma once
// tanh for the damper models' hot path (the plant evaluates it four times per RK4 step, the
// exact inverse a few to some thirty times per control cycle): tanh |y| = (1 − e)/(1 + e) with
// e = exp(−2|y|), ±1 beyond |y| = 19 (1 − tanh 19 < 2^-54), odd, NaN in, NaN out.
//
// exp is ExpNegative below, not glibc's: the same operations on a double or on a vector of
// them, so that SimulateBatch's SIMD lanes (bench/engine/batch_kernel_impl.hpp) compute
// bitwise what a scalar run computes. Its error is within 2 ulp of e^x on [−39, 0]; tanh's
// absolute error stays below 3e-16 everywhere (tests/damper/mr_tanh_damper_test.cpp: a dense
// grid against long-double tanh), the relative error growing as 1e-16/|y| towards 0, where
// tanh is multiplied by a yield force of at most a few kN (a force moves by < 1e-12 N).
#include <cmath>
#include <cstdint>

namespace seatbench::damper {

namespace tanh_detail {
inline constexpr double kLog2e = 0x1.71547652b82fep0;
inline constexpr double kLn2Hi = 0x1.62e42fee00000p-1;  // ln 2's leading 32 bits: n·kLn2Hi is exact
inline constexpr double kLn2Lo = 0x1.a39ef35793c76p-33;
inline constexpr double kShift = 0x1.8p52;  // x + 1.5·2^52 rounds x to an integer, kept in the low bits
inline constexpr std::uint64_t kShiftBits = 0x4338000000000000ULL;
}  // namespace tanh_detail

// e^x for x in [−39, 0] on a double (U = std::uint64_t) or a vector of doubles (U the unsigned
// vector of the same width; Tag keeps each instruction set's copy apart): x = n ln 2 + r with
// |r| ≤ ln 2/2 (n by the 1.5·2^52 rounding; ln 2 in two parts), e^r by its Taylor series to
// r^13/13! (truncation below 4e-18 relative) in Estrin's scheme (a short dependency chain: the
// scalar loop waits on it), 2^n put into the exponent bits. A NaN gives NaN.
template <class D, class U, class Tag = void>
inline D ExpNegative(D x) noexcept {
  using namespace tanh_detail;
  const D k = x * kLog2e + kShift;
  const D n = k - kShift;
  const D r = (x - n * kLn2Hi) - n * kLn2Lo;
  const D r2 = r * r;
  const D r4 = r2 * r2;
  const D r8 = r4 * r4;
  // 1/k! in pairs (c_2i + c_2i+1 r)
  const D p0 = 1.0 + 1.0 * r;
  const D p1 = 0.5 + (1.0 / 6.0) * r;
  const D p2 = (1.0 / 24.0) + (1.0 / 120.0) * r;
  const D p3 = (1.0 / 720.0) + (1.0 / 5040.0) * r;
  const D p4 = (1.0 / 40320.0) + (1.0 / 362880.0) * r;
  const D p5 = (1.0 / 3628800.0) + (1.0 / 39916800.0) * r;
  const D p6 = (1.0 / 479001600.0) + (1.0 / 6227020800.0) * r;
  const D q0 = p0 + p1 * r2;
  const D q1 = p2 + p3 * r2;
  const D q2 = p4 + p5 * r2;
  const D s0 = q0 + q1 * r4;
  const D s1 = q2 + p6 * r4;
  const D p = s0 + s1 * r8;
  const U scale = ((__builtin_bit_cast(U, k) - kShiftBits) + 1023ULL) << 52;
  return p * __builtin_bit_cast(D, scale);
}

inline double Tanh(double y) noexcept {
  const double a = std::abs(y);
  if (a > 19.0) return std::copysign(1.0, y);
  const double e = ExpNegative<double, std::uint64_t>(-2.0 * a);
  return std::copysign((1.0 - e) / (1.0 + e), y);
}

}  // namespace seatbench::damper
