// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cmath>
#include <cstddef>
#include <string>

#include <radar_extract/error.hpp>

/// @brief Closed-form false-alarm and detection probabilities of CFAR detectors on
/// exponentially distributed power (square-law detected Rayleigh noise), for the threshold
/// `S = T * Z` with N reference cells (N/2 per half) and Z the estimator's clutter power:
/// CA Z = mean of N; GO/SO Z = max/min of the half means; OS Z = k-th smallest (1-based).
namespace radar_extract::cfar::analysis {

namespace detail {
inline void check_cells(std::size_t n, const char* who) {
  if (n == 0) throw input_error(who, "needs at least one reference cell");
}
inline void check_pfa(double pfa, const char* who) {
  if (!(pfa > 0.0 && pfa < 1.0)) throw input_error(who, "pfa must lie in (0, 1)");
}
inline void check_scale(double t, const char* who) {
  if (!(t >= 0.0) || !std::isfinite(t)) throw input_error(who, "T must be finite and >= 0");
}
/// Decreasing pfa(T) inverted by bisection on T in [0, hi] (doubling hi until bracketed).
template <class F>
[[nodiscard]] double invert(F pfa_of, double pfa) {
  double lo = 0.0;
  double hi = 1.0;
  while (pfa_of(hi) > pfa) {
    lo = hi;
    hi *= 2.0;
    if (hi > 1e300) throw input_error("cfar::analysis", "pfa is below what any T reaches");
  }
  for (int i = 0; i < 200 && hi - lo > 1e-13 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (pfa_of(mid) > pfa ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}
}  // namespace detail

/// CA: Pfa = (1 + T/N)^-N.
[[nodiscard]] inline double ca_pfa(double t, std::size_t n) {
  detail::check_cells(n, "cfar::analysis::ca_pfa");
  detail::check_scale(t, "cfar::analysis::ca_pfa");
  const auto nn = static_cast<double>(n);
  return std::exp(-nn * std::log1p(t / nn));
}
/// CA: T = N (Pfa^(-1/N) - 1), equation (2) of the paper.
[[nodiscard]] inline double ca_scale(double pfa, std::size_t n) {
  detail::check_cells(n, "cfar::analysis::ca_scale");
  detail::check_pfa(pfa, "cfar::analysis::ca_scale");
  const auto nn = static_cast<double>(n);
  return nn * std::expm1(-std::log(pfa) / nn);
}

/// SO (CASO): with h = N/2 and tau = T/h (the multiplier on a half *sum*),
/// Pfa = 2 Σ_{k<h} C(h-1+k, k) (2+tau)^-(h+k) (Weiss 1982).
[[nodiscard]] inline double so_pfa(double t, std::size_t n) {
  detail::check_cells(n, "cfar::analysis::so_pfa");
  detail::check_scale(t, "cfar::analysis::so_pfa");
  if (n % 2 != 0) throw input_error("cfar::analysis::so_pfa", "N must be even");
  const std::size_t h = n / 2;
  const double tau = t / static_cast<double>(h);
  const double hd = static_cast<double>(h);
  double s = 0.0;
  for (std::size_t k = 0; k < h; ++k) {
    const double kd = static_cast<double>(k);
    const double log_binom = std::lgamma(hd + kd) - std::lgamma(kd + 1.0) - std::lgamma(hd);
    s += std::exp(log_binom - (hd + kd) * std::log(2.0 + tau));
  }
  return 2.0 * s;
}
/// GO (CAGO): Pfa = 2 (1+tau)^-h - Pfa_SO, tau = T/h.
[[nodiscard]] inline double go_pfa(double t, std::size_t n) {
  const double so = so_pfa(t, n);
  const double h = static_cast<double>(n / 2);
  return 2.0 * std::exp(-h * std::log1p(t / h)) - so;
}
/// OS: Pfa = Π_{i<k} (N-i) / (N-i+T), k 1-based (Rohling 1983).
[[nodiscard]] inline double os_pfa(double t, std::size_t n, std::size_t k) {
  detail::check_cells(n, "cfar::analysis::os_pfa");
  detail::check_scale(t, "cfar::analysis::os_pfa");
  if (k < 1 || k > n) throw input_error("cfar::analysis::os_pfa", "k must lie in [1, N]");
  double log_p = 0.0;
  for (std::size_t i = 0; i < k; ++i) {
    const auto m = static_cast<double>(n - i);
    log_p -= std::log1p(t / m);
  }
  return std::exp(log_p);
}

/// T for a target Pfa (bisection on the closed forms above).
[[nodiscard]] inline double so_scale(double pfa, std::size_t n) {
  detail::check_pfa(pfa, "cfar::analysis::so_scale");
  return detail::invert([n](double t) { return so_pfa(t, n); }, pfa);
}
[[nodiscard]] inline double go_scale(double pfa, std::size_t n) {
  detail::check_pfa(pfa, "cfar::analysis::go_scale");
  return detail::invert([n](double t) { return go_pfa(t, n); }, pfa);
}
[[nodiscard]] inline double os_scale(double pfa, std::size_t n, std::size_t k) {
  detail::check_pfa(pfa, "cfar::analysis::os_scale");
  return detail::invert([n, k](double t) { return os_pfa(t, n, k); }, pfa);
}

/// CA detection probability for a Swerling I target of linear SNR `snr`:
/// Pd = (1 + T / (N (1 + snr)))^-N.
[[nodiscard]] inline double ca_pd_swerling1(double t, std::size_t n, double snr) {
  detail::check_cells(n, "cfar::analysis::ca_pd_swerling1");
  detail::check_scale(t, "cfar::analysis::ca_pd_swerling1");
  if (!(snr >= 0.0)) throw input_error("cfar::analysis::ca_pd_swerling1", "snr must be >= 0");
  const auto nn = static_cast<double>(n);
  return std::exp(-nn * std::log1p(t / (nn * (1.0 + snr))));
}

}  // namespace radar_extract::cfar::analysis
