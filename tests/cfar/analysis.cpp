// SPDX-License-Identifier: BSD-3-Clause
#include <cmath>
#include <random>
#include <string>

#include <doctest/doctest.h>

#include <radar_extract/cfar/analysis.hpp>
#include <radar_extract/cfar/every_bin_grouping.hpp>
#include <radar_extract/cfar/identity_law.hpp>
#include <radar_extract/cfar/variants.hpp>

namespace cfar = radar_extract::cfar;
namespace an = radar_extract::cfar::analysis;

namespace {

// Release: ~1e6 cells per run; Debug/sanitizers: 5x fewer, with correspondingly wider sigma.
#ifdef NDEBUG
constexpr std::size_t mc_rows = 500;
#else
constexpr std::size_t mc_rows = 100;
#endif
constexpr std::size_t mc_bins = 2112;
const cfar::reference_window window{5, 50};  // N = 100, guard 5
const cfar::range_gate everything{-1.0, 1e12};

/// Float scan of i.i.d. unit-mean exponential power (square-law detected Rayleigh noise).
radar_extract::polar_scan<float> noise_scan(std::uint32_t seed) {
  radar_extract::polar_scan<float> s(mc_rows, mc_bins, 1.0, 0.0);
  std::mt19937_64 rng(seed);
  std::exponential_distribution<float> e(1.0F);
  for (auto& x : s.samples()) x = e(rng);
  return s;
}

template <class E>
using mc_detector =
    cfar::detector<E, cfar::scaled_threshold, cfar::identity_law, cfar::every_bin_grouping>;

template <class E>
void check_pfa(const radar_extract::polar_scan<float>& scan, E estimator, double t, double pfa,
               const char* name) {
  const mc_detector<E> d{.estimator = estimator,
                         .threshold = {t},
                         .window = window,
                         .gate = everything,
                         .mode = cfar::fidelity::paper};
  radar_extract::point_cloud cloud;
  d.extract(scan.view(), cloud);
  const double cells = static_cast<double>(mc_rows * (mc_bins - 2 * window.reach() - 1));
  const double expected = cells * pfa;
  const double sigma = std::sqrt(cells * pfa * (1.0 - pfa));
  INFO(std::string(name) << " pfa " << pfa << ": " << cloud.size() << " false alarms, expected "
                         << expected << " +- " << sigma);
  CHECK(std::abs(static_cast<double>(cloud.size()) - expected) <= 4.0 * sigma);
}

}  // namespace

TEST_CASE("closed forms are consistent") {
  for (const double pfa : {1e-2, 1e-3, 1e-4}) {
    CHECK(an::ca_pfa(an::ca_scale(pfa, 100), 100) == doctest::Approx(pfa).epsilon(1e-9));
    CHECK(an::go_pfa(an::go_scale(pfa, 100), 100) == doctest::Approx(pfa).epsilon(1e-9));
    CHECK(an::so_pfa(an::so_scale(pfa, 100), 100) == doctest::Approx(pfa).epsilon(1e-9));
    CHECK(an::os_pfa(an::os_scale(pfa, 100, 75), 100, 75) == doctest::Approx(pfa).epsilon(1e-9));
    // the order the literature gives: SO needs the largest T, GO the smallest
    CHECK(an::so_scale(pfa, 100) > an::ca_scale(pfa, 100));
    CHECK(an::go_scale(pfa, 100) < an::ca_scale(pfa, 100));
  }
  // the paper's reference value: Pfa 5e-5 with N = 100 gives T = 10.41
  CHECK(an::ca_scale(5e-5, 100) == doctest::Approx(10.41).epsilon(1e-3));
  // GO + SO = 2 x (one half) for every T
  CHECK(an::go_pfa(7.0, 100) + an::so_pfa(7.0, 100) ==
        doctest::Approx(2.0 * std::pow(1.0 + 7.0 / 50.0, -50.0)));
  CHECK(an::so_pfa(0.0, 100) == doctest::Approx(1.0));
  CHECK(an::ca_pd_swerling1(an::ca_scale(1e-3, 100), 100, 0.0) == doctest::Approx(1e-3));
  CHECK_THROWS_AS((void)an::ca_scale(0.0, 100), radar_extract::input_error);
  CHECK_THROWS_AS((void)an::os_pfa(1.0, 100, 0), radar_extract::input_error);
}

TEST_CASE("Monte Carlo false-alarm rates of CA, GO, SO and OS match the closed forms") {
  const auto scan = noise_scan(20240917U);
  for (const double pfa : {1e-2, 1e-3, 1e-4}) {
    check_pfa(scan, cfar::cell_average{}, an::ca_scale(pfa, 100), pfa, "CA");
    check_pfa(scan, cfar::greatest_of{}, an::go_scale(pfa, 100), pfa, "GO");
    check_pfa(scan, cfar::smallest_of{}, an::so_scale(pfa, 100), pfa, "SO");
    check_pfa(scan, cfar::order_statistic{.k = 75}, an::os_scale(pfa, 100, 75), pfa, "OS");
  }
}

TEST_CASE("Monte Carlo detection probability of CA on a Swerling I target") {
  // Targets every 2*reach+1 bins (no target in another's window), exponential with mean
  // 1 + snr; reference cells are unit noise.
  const std::size_t spacing = 2 * window.reach() + 2;
  radar_extract::polar_scan<float> scan = noise_scan(77U);
  std::mt19937_64 rng(5U);
  const double t = an::ca_scale(1e-4, 100);
  for (const double snr_db : {10.0, 15.0, 20.0}) {
    const double snr = std::pow(10.0, snr_db / 10.0);
    std::exponential_distribution<double> target(1.0 / (1.0 + snr));
    std::size_t trials = 0;
    for (std::size_t a = 0; a < mc_rows; ++a)
      for (std::size_t j = window.reach() + 1; j + window.reach() < mc_bins; j += spacing) {
        scan.at(a, j) = static_cast<float>(target(rng));
        ++trials;
      }
    const mc_detector<cfar::cell_average> d{
        .threshold = {t}, .window = window, .gate = everything, .mode = cfar::fidelity::paper};
    radar_extract::point_cloud cloud;
    d.extract(scan.view(), cloud);
    std::size_t hits = 0;
    for (const auto& p : cloud) {
      const auto j = static_cast<std::size_t>(p.range_m);
      if (j >= window.reach() + 1 && (j - window.reach() - 1) % spacing == 0) ++hits;
    }
    const double pd = an::ca_pd_swerling1(t, 100, snr);
    const double n = static_cast<double>(trials);
    INFO("SNR " << snr_db << " dB: " << hits << " of " << trials << ", expected Pd " << pd);
    CHECK(std::abs(static_cast<double>(hits) - n * pd) <= 4.0 * std::sqrt(n * pd * (1.0 - pd)));
  }
}
