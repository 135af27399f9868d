// RGBDLAB_VECTOR_CLONES must not change a single bit: the same loops compiled with and without it
// (AVX2 on a machine that has it, the x86-64 baseline otherwise) give the same floats and doubles.
// A clone that fused multiply-adds (an "fma" clone, say) rounds once instead of twice
// and fails here.

#include "core/vector_clones.hpp"

#include <bit>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace rgbdlab {
namespace {

// the kinds of operations of the sensor's and the searches' loops: products and sums, division,
// square roots, conversions and choices, in float and in double
#define RGBDLAB_TEST_LOOP_BODY                                                                    \
  for (size_t i = 0; i < a.size(); ++i) {                                                         \
    const float x = a[i] * b[i] + c[i];                                                           \
    const float y = std::sqrt(std::abs(x)) / (b[i] + 2.0f);                                       \
    const double d = static_cast<double>(a[i]) * c[i] + static_cast<double>(b[i]) * x;            \
    out_f[i] = (x > y ? x : y) * 255.0f + static_cast<float>(static_cast<int>(y * 8.0f));         \
    out_d[i] = std::sqrt(d * d + 1.0) - static_cast<double>(static_cast<long>(d * 1000.0 + 0.5)); \
  }

RGBDLAB_VECTOR_CLONES void Cloned(const std::vector<float>& a,
                                  const std::vector<float>& b,
                                  const std::vector<float>& c,
                                  std::vector<float>& out_f,
                                  std::vector<double>& out_d) {
  RGBDLAB_TEST_LOOP_BODY
}

void Baseline(const std::vector<float>& a,
              const std::vector<float>& b,
              const std::vector<float>& c,
              std::vector<float>& out_f,
              std::vector<double>& out_d){RGBDLAB_TEST_LOOP_BODY}

TEST(VectorClones, GiveTheBaselinesBits) {
  constexpr size_t kN = 100003;  // not a multiple of any vector width: the loops' tails too
  std::mt19937 engine(7);
  std::uniform_real_distribution<float> uniform(-3.0f, 3.0f);
  std::vector<float> a(kN), b(kN), c(kN);
  for (size_t i = 0; i < kN; ++i) {
    a[i] = uniform(engine);
    b[i] = std::abs(uniform(engine));
    c[i] = uniform(engine) * 1e-3f;
  }
  std::vector<float> cloned_f(kN), baseline_f(kN);
  std::vector<double> cloned_d(kN), baseline_d(kN);
  Cloned(a, b, c, cloned_f, cloned_d);
  Baseline(a, b, c, baseline_f, baseline_d);
  size_t differ = 0;
  for (size_t i = 0; i < kN; ++i) {
    differ +=
        std::bit_cast<std::uint32_t>(cloned_f[i]) != std::bit_cast<std::uint32_t>(baseline_f[i]);
    differ +=
        std::bit_cast<std::uint64_t>(cloned_d[i]) != std::bit_cast<std::uint64_t>(baseline_d[i]);
  }
  EXPECT_EQ(differ, 0u);
}

}  // namespace
}  // namespace rgbdlab
