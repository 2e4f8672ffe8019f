// SPDX-License-Identifier: BSD-3-Clause
#include <cmath>
#include <cstdint>
#include <vector>

#include <doctest/doctest.h>

#include <radar_extract/sim/detail/receiver_compression.hpp>
#include <radar_extract/sim/detail/tables.hpp>
#include <radar_extract/sim/random.hpp>

namespace detail = radar_extract::sim::detail;

TEST_CASE("sim tables: the quantiser table equals the exact rule") {
  const auto& q = detail::quantiser::instance();
  // Every integer count below the table switch, exactly.
  for (int n = 0; n < 1024; ++n)
    CHECK(q.byte_of(static_cast<float>(n)) == detail::quantiser::exact(n));
  // Random powers over the whole byte range: equal except within 0.03 byte of a rounding edge.
  radar_extract::sim::random_stream r(3);
  int mismatches = 0;
  for (int i = 0; i < 20000; ++i) {
    const double b = r.uniform(0.0, 260.0);
    const auto p = static_cast<float>(std::pow(10.0, b / 20.0));
    const int got = q.byte_of(p), want = detail::quantiser::exact(static_cast<double>(p));
    if (got != want) {
      ++mismatches;
      const double exact_b = 20.0 * std::log10(std::floor(static_cast<double>(p) + 0.5));
      CHECK(std::abs(exact_b - std::floor(exact_b) - 0.5) < 0.03);
    }
  }
  CHECK(mismatches < 200);
  CHECK(detail::quantiser::exact(0.4) == 0);
  CHECK(detail::quantiser::exact(2.0) == 6);
  CHECK(detail::quantiser::exact(1e20) == 255);
}

TEST_CASE("sim tables: the row quantiser and receiver compression equal the scalar rules") {
  const auto& q = detail::quantiser::instance();
  radar_extract::sim::random_stream r(11);
  // Powers from 0 to far above full scale, with the table switch and integer counts exact.
  std::vector<float> power;
  for (int i = 0; i < 3001; ++i)
    power.push_back(static_cast<float>(std::pow(10.0, r.uniform(-2.0, 280.0) / 20.0)));
  for (const float p : {0.0F, 0.49F, 0.5F, 1023.0F, 1023.49F, 1023.5F, 1024.0F, 1.0e20F})
    power.push_back(p);
  std::vector<std::uint8_t> bytes(power.size());
  std::vector<std::int32_t> index(power.size());
  q.bytes_of(power.data(), bytes.data(), power.size(), index.data());
  for (std::size_t j = 0; j < power.size(); ++j) CHECK(bytes[j] == q.byte_of(power[j]));
  for (int n = 0; n < 1024; ++n)
    CHECK(q.byte_of(static_cast<float>(n)) == detail::quantiser::exact(n));

  const float sat = 1.0e8F;
  std::vector<float> compressed = power;
  detail::compress_powers(compressed.data(), compressed.size(), sat);
  std::size_t changed = 0;
  for (std::size_t j = 0; j < power.size(); ++j) {
    const float p = power[j];
    const float want = p > 0.01F * sat ? p * sat / (p + sat) : p;
    CHECK(compressed[j] == want);
    CHECK(compressed[j] <= p);
    changed += compressed[j] != p ? 1U : 0U;
  }
  CHECK(changed > 100);  // the curve was applied (not a no-op)
}

TEST_CASE("sim tables: exponential inverse CDF and range kernel") {
  const auto& e = detail::exponential_table();
  double sum = 0.0;
  for (std::size_t k = 0; k < e.size(); ++k) {
    sum += static_cast<double>(e[k]);
    if (k > 0) CHECK(e[k] > e[k - 1]);
  }
  CHECK(sum / static_cast<double>(e.size()) == doctest::Approx(1.0).epsilon(0.003));
  const detail::range_kernel k(4.0, -15.0, 3.0);
  CHECK(k.half >= 6);
  // The middle phase peaks at the centre tap with weight ~1 and falls off symmetrically.
  const float* w = k.at_phase(k.phases / 2);
  CHECK(w[k.half] == doctest::Approx(1.0).epsilon(0.01));
  CHECK(w[k.half + 2] < w[k.half]);
  // -3 dB width of about 4 bins: two bins off-centre the main lobe is near one half.
  CHECK(static_cast<double>(w[k.half + 2]) == doctest::Approx(0.5).epsilon(0.1));
}

TEST_CASE("sim tables: fast_atan2 agrees with std::atan2") {
  radar_extract::sim::random_stream r(12);
  double worst = 0.0;
  for (int i = 0; i < 20000; ++i) {
    const double y = r.uniform(-100, 100), x = r.uniform(-100, 100);
    worst = std::max(worst, std::abs(detail::fast_atan2(y, x) - std::atan2(y, x)));
  }
  CHECK(worst < 2e-6);
  CHECK(detail::fast_atan2(0.0, -1.0) == doctest::Approx(3.141592653589793));
  CHECK(detail::fast_atan2(0.0, 0.0) == 0.0);
}
