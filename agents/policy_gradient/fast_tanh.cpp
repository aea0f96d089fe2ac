#include "agents/policy_gradient/fast_tanh.hpp"

#include <immintrin.h>

#include <Eigen/Core>
#include <cmath>

namespace rl {
namespace detail {

bool has_avx2_fma() {
  static const bool supported = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return supported;
}

// Intrinsics only (no inline library code compiled for AVX2 that the linker
// could share with the portable path).
__attribute__((target("avx2,fma"))) void tanh_avx2(float* values, std::int64_t count) {
  const __m256 sign = _mm256_set1_ps(-0.0f);
  const __m256 cap = _mm256_set1_ps(9.0f);
  const __m256 minus_two = _mm256_set1_ps(-2.0f);
  const __m256 log2e = _mm256_set1_ps(1.44269504088896341f);
  // ln 2 split so that k * ln2_high is exact for the k that occur (|k| <= 26).
  const __m256 ln2_high = _mm256_set1_ps(0.693359375f);
  const __m256 ln2_low = _mm256_set1_ps(-2.12194440e-4f);
  const __m256 one = _mm256_set1_ps(1.0f);
  const __m256 small_limit = _mm256_set1_ps(0.125f);
  std::int64_t i = 0;
  for (; i + 8 <= count; i += 8) {
    const __m256 x = _mm256_loadu_ps(values + i);
    const __m256 a = _mm256_min_ps(_mm256_andnot_ps(sign, x), cap);
    const __m256 y = _mm256_mul_ps(a, minus_two);
    const __m256 k =
        _mm256_round_ps(_mm256_mul_ps(y, log2e), _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
    __m256 r = _mm256_fnmadd_ps(k, ln2_high, y);
    r = _mm256_fnmadd_ps(k, ln2_low, r);
    __m256 p = _mm256_set1_ps(1.0f / 720);
    p = _mm256_fmadd_ps(p, r, _mm256_set1_ps(1.0f / 120));
    p = _mm256_fmadd_ps(p, r, _mm256_set1_ps(1.0f / 24));
    p = _mm256_fmadd_ps(p, r, _mm256_set1_ps(1.0f / 6));
    p = _mm256_fmadd_ps(p, r, _mm256_set1_ps(0.5f));
    p = _mm256_fmadd_ps(p, r, one);
    p = _mm256_fmadd_ps(p, r, one);
    const __m256i exponent =
        _mm256_slli_epi32(_mm256_add_epi32(_mm256_cvtps_epi32(k), _mm256_set1_epi32(127)), 23);
    const __m256 e = _mm256_mul_ps(p, _mm256_castsi256_ps(exponent));
    const __m256 large = _mm256_div_ps(_mm256_sub_ps(one, e), _mm256_add_ps(one, e));
    const __m256 a2 = _mm256_mul_ps(a, a);
    __m256 s = _mm256_set1_ps(-17.0f / 315);
    s = _mm256_fmadd_ps(s, a2, _mm256_set1_ps(2.0f / 15));
    s = _mm256_fmadd_ps(s, a2, _mm256_set1_ps(-1.0f / 3));
    s = _mm256_fmadd_ps(s, a2, one);
    const __m256 small = _mm256_mul_ps(s, a);
    const __m256 magnitude =
        _mm256_blendv_ps(large, small, _mm256_cmp_ps(a, small_limit, _CMP_LT_OQ));
    _mm256_storeu_ps(values + i, _mm256_or_ps(magnitude, _mm256_and_ps(x, sign)));
  }
  for (; i < count; ++i) values[i] = std::tanh(values[i]);
}

void tanh_portable(float* values, std::int64_t count) {
  Eigen::Map<Eigen::ArrayXf> array(values, count);
  array = array.tanh();
}

}  // namespace detail

void tanh_in_place(float* values, std::int64_t count) {
  if (detail::has_avx2_fma()) {
    detail::tanh_avx2(values, count);
  } else {
    detail::tanh_portable(values, count);
  }
}

}  // namespace rl
