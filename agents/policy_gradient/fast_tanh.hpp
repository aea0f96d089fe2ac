#pragma once
// tanh over a float buffer, in place, as fast as this CPU allows: the hidden
// activations of PPO's networks are a sixth of its training time.
//
// With AVX2 and FMA (checked at run time) 8 lanes at a time: tanh|x| =
// (1 - e) / (1 + e) with e = exp(-2|x|) (range-reduced to 2^k exp(r),
// |r| <= ln2/2, exp(r) by its Taylor polynomial to degree 6), and
// x - x^3/3 + 2x^5/15 - 17x^7/315 below |x| = 1/8, where 1 - e cancels;
// |x| is capped at 9 (tanh 9 is 1 in float). Within 1.3e-7 of tanh, 7e-7
// relative. Otherwise Eigen's vectorised rational approximation (SSE2).

#include <cstdint>

namespace rl {

void tanh_in_place(float* values, std::int64_t count);

namespace detail {
/// The two paths, for tests; tanh_avx2 only where has_avx2_fma().
bool has_avx2_fma();
void tanh_avx2(float* values, std::int64_t count);
void tanh_portable(float* values, std::int64_t count);
}  // namespace detail

}  // namespace rl
