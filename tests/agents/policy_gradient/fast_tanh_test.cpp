// Both tanh paths agree with std::tanh across the float range that matters,
// tails, signs, zero and lengths that are not a multiple of the vector width.
#include "agents/policy_gradient/fast_tanh.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace rl {
namespace {

std::vector<float> inputs() {
  std::vector<float> x;
  for (double v = -20; v <= 20; v += 1.0 / 4096) x.push_back(static_cast<float>(v));
  for (double v = -0.2; v <= 0.2; v += 1e-6) x.push_back(static_cast<float>(v));
  x.push_back(0.0f);
  x.push_back(-0.0f);
  x.push_back(1e-30f);
  x.push_back(1e30f);
  x.push_back(-1e30f);
  return x;
}

void expect_close_to_tanh(void (*tanh_fn)(float*, std::int64_t), double abs_tol, double rel_tol) {
  const auto x = inputs();
  auto y = x;
  tanh_fn(y.data(), static_cast<std::int64_t>(y.size()));
  double worst_abs = 0, worst_rel = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double exact = std::tanh(static_cast<double>(x[i]));
    const double error = std::abs(y[i] - exact);
    worst_abs = std::max(worst_abs, error);
    if (exact != 0) worst_rel = std::max(worst_rel, error / std::abs(exact));
    ASSERT_EQ(std::signbit(y[i]), std::signbit(x[i])) << "at " << x[i];
  }
  EXPECT_LE(worst_abs, abs_tol);
  EXPECT_LE(worst_rel, rel_tol);
}

TEST(FastTanh_Unit, AvxPathIsWithinAFewUlpOfTanh) {
  if (!detail::has_avx2_fma()) GTEST_SKIP() << "this CPU has no AVX2/FMA";
  expect_close_to_tanh(detail::tanh_avx2, 2e-7, 1e-6);
}

TEST(FastTanh_Unit, PortablePathIsWithinAFewUlpOfTanh) {
  expect_close_to_tanh(detail::tanh_portable, 5e-7, 1e-6);
}

TEST(FastTanh_Unit, HandlesEveryLength) {
  for (int n = 0; n < 20; ++n) {
    std::vector<float> y(static_cast<std::size_t>(n), 0.5f);
    tanh_in_place(y.data(), n);
    for (float v : y) EXPECT_NEAR(v, std::tanh(0.5), 2e-7) << "length " << n;
  }
}

}  // namespace
}  // namespace rl
