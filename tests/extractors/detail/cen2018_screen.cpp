// SPDX-License-Identifier: BSD-3-Clause
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <doctest/doctest.h>

#include <radar_extract/extractors/detail/cen2018_screen.hpp>
#include <radar_extract/extractors/detail/gaussian_kernel.hpp>

namespace ex = radar_extract::extractors;
using ex::detail::cen2018_bands;

namespace {

// Rows built to stress the bound: extremes next to each other, lone spikes, steps, ramps, flat
// stretches, saturated runs and plain noise.
std::vector<std::vector<std::uint8_t>> adversarial_rows(std::size_t len, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> byte(0, 255);
  std::normal_distribution<double> noise(60.0, 12.0);
  std::vector<std::vector<std::uint8_t>> rows;
  auto add = [&](auto&& value) {
    std::vector<std::uint8_t> r(len);
    for (std::size_t j = 0; j < len; ++j) r[j] = static_cast<std::uint8_t>(value(j));
    rows.push_back(r);
  };
  add([](std::size_t j) { return j % 2 == 0 ? 0 : 255; });
  add([](std::size_t j) { return j % 37 == 0 ? 255 : 0; });
  add([](std::size_t j) { return j % 53 == 0 ? 0 : 255; });
  add([&](std::size_t j) { return j < len / 2 ? 10 : 250; });
  add([&](std::size_t j) { return (j * 255) / len; });
  add([](std::size_t) { return 77; });
  add([&](std::size_t j) { return (j / 25) % 2 == 0 ? 255 : 40; });
  add([&](std::size_t) { return byte(rng); });
  add([&](std::size_t) { return std::clamp(std::lround(noise(rng)), 0L, 255L); });
  add([&](std::size_t j) {
    const double v = noise(rng) + (j % 200 < 8 ? 150.0 : 0.0);
    return std::clamp(std::lround(v), 0L, 255L);
  });
  return rows;
}

// Exact (double) blur of q = v/2 - mean at the interior cell i, and q there.
double exact_p(const std::vector<std::uint8_t>& v, std::size_t i, const std::vector<double>& w,
               double mean) {
  const std::size_t mu = w.size() / 2;
  double p = 0.0;
  for (std::size_t t = 0; t < w.size(); ++t) p += w[t] * (v[i + t - mu] / 2.0 - mean);
  return p;
}

template <class Sample>
std::vector<std::uint32_t> screen(const std::vector<Sample>& v, const cen2018_bands& bands,
                                  double upper_limit, double spread_limit) {
  ex::detail::cen2018_screen_scratch<Sample> s;
  std::vector<std::uint32_t> out;
  ex::detail::cen2018_screen_row(v.data(), v.size(), bands, upper_limit, spread_limit, s, out);
  return out;
}

}  // namespace

TEST_CASE("cen2018 bands: radii 0 < ... < mu, masses summing to 1, ladder levels fit") {
  for (const double sigma : {0.5, 1.0, 2.5, 6.0, 10.0, 40.0}) {
    const auto w = ex::detail::gaussian_kernel(sigma);
    const cen2018_bands b(w);
    REQUIRE(b.radius.size() >= 2);
    CHECK(b.radius.front() == 0);
    CHECK(b.radius.back() == w.size() / 2);
    double total = 0.0;
    for (std::size_t k = 0; k < b.radius.size(); ++k) {
      if (k > 0) CHECK(b.radius[k] > b.radius[k - 1]);
      const std::size_t n = 2 * b.radius[k] + 1;
      CHECK((std::size_t{1} << b.level[k]) <= n);
      CHECK((std::size_t{2} << b.level[k]) > n);
      CHECK(b.fixed[k] >= b.mass[k] * 65536.0);
      total += b.mass[k];
    }
    CHECK(total == doctest::Approx(1.0).epsilon(1e-12));
  }
}

TEST_CASE("cen2018 screen is conservative: every excluded cell has y <= thres") {
  std::size_t excluded_total = 0;
  std::size_t cells_total = 0;
  for (const double sigma : {2.5, 6.0, 10.0}) {
    const auto w = ex::detail::gaussian_kernel(sigma);
    const cen2018_bands bands(w);
    const std::size_t mu = w.size() / 2;
    for (unsigned seed = 1; seed <= 3; ++seed) {
      for (const auto& v : adversarial_rows(400, seed)) {
        double mean = 0.0;
        for (const auto b : v) mean += b / 2.0;
        mean /= static_cast<double>(v.size());
        for (const double mean_shift : {0.0, -20.0, 35.0}) {  // the window mean need not be v's
          const double m = mean + mean_shift;
          for (const double thres : {0.5, 3.0, 9.0, 40.0}) {
            const auto cand = screen(v, bands, 2.0 * (thres + m), 2.0 * thres);
            REQUIRE(std::is_sorted(cand.begin(), cand.end()));
            std::vector<bool> is_cand(v.size(), false);
            for (const auto c : cand) is_cand[c] = true;
            std::size_t edge_excluded = 0;
            std::size_t violations = 0;
            for (std::size_t i = 0; i < v.size(); ++i) {
              if (i < mu || i + mu >= v.size()) {
                edge_excluded += is_cand[i] ? 0U : 1U;  // taps leave the row: never excluded
                continue;
              }
              ++cells_total;
              if (is_cand[i]) continue;
              ++excluded_total;
              const double q = v[i] / 2.0 - m;
              const double p = exact_p(v, i, w, m);
              // The screen's claim, and the Cen 2018 attenuation for any sigma_q it implies.
              if (std::max(p, 0.0) + std::max(q - p, 0.0) > thres + 1e-9) ++violations;
              for (const double sq : {0.3, 2.0, 8.0}) {
                const double nqp = std::exp(-0.5 * ((q - p) / sq) * ((q - p) / sq));
                const double npp = std::exp(-0.5 * (p / sq) * (p / sq));
                if (q * (1 - nqp) + p * (nqp - npp) > thres + 1e-9) ++violations;
              }
            }
            CHECK(edge_excluded == 0);
            CHECK(violations == 0);
          }
        }
      }
    }
  }
  // The screen must also do its job: most cells of these rows are excluded at some threshold.
  CHECK(excluded_total > cells_total / 4);
}

TEST_CASE("cen2018 screen: the float path is conservative too") {
  const auto w = ex::detail::gaussian_kernel(6.0);
  const cen2018_bands bands(w);
  const std::size_t mu = w.size() / 2;
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> jitter(-0.45F, 0.45F);
  std::size_t excluded = 0;
  for (const auto& bytes : adversarial_rows(300, 9)) {
    std::vector<float> v(bytes.size());
    for (std::size_t j = 0; j < v.size(); ++j)
      v[j] = std::clamp(static_cast<float>(bytes[j]) + jitter(rng), 0.0F, 255.0F);
    double mean = 0.0;
    for (const float x : v) mean += static_cast<double>(x) / 2.0;
    mean /= static_cast<double>(v.size());
    const double thres = 6.0;
    // The float sums are off by < 2^-22 K max|v|: the caller's margin.
    const double margin = 1e-3;
    const auto cand = screen(v, bands, 2.0 * (thres + mean) - margin, 2.0 * thres - margin);
    std::vector<bool> is_cand(v.size(), false);
    for (const auto c : cand) is_cand[c] = true;
    std::size_t violations = 0;
    for (std::size_t i = mu; i + mu < v.size(); ++i) {
      if (is_cand[i]) continue;
      ++excluded;
      double p = 0.0;
      for (std::size_t t = 0; t < w.size(); ++t)
        p += w[t] * (static_cast<double>(v[i + t - mu]) / 2.0 - mean);
      const double q = static_cast<double>(v[i]) / 2.0 - mean;
      if (std::max(p, 0.0) + std::max(q - p, 0.0) > thres + 1e-9) ++violations;
    }
    CHECK(violations == 0);
  }
  CHECK(excluded > 0);
}

TEST_CASE("cen2018 screen: rows no longer than the kernel are all candidates") {
  const auto w = ex::detail::gaussian_kernel(10.0);
  const cen2018_bands bands(w);
  const std::vector<std::uint8_t> v(w.size() - 1, 50);
  CHECK(screen(v, bands, 1e6, 1e6).size() == v.size());
  CHECK(screen(v, bands, -1.0, -1.0).size() == v.size());
}
