// SPDX-License-Identifier: BSD-3-Clause
// Writes the theory curves of the shipped CFAR estimators on exponential (square-law
// Rayleigh) noise: Pfa versus T (closed forms) and Pd versus SNR for a Swerling I target
// at a design Pfa (closed form for CA; Monte Carlo through cfar::detector for CA, GO, SO,
// OS). Exits non-zero if the CA Monte Carlo disagrees with its closed form (> 4 sigma).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <radar_extract/cfar/analysis.hpp>
#include <radar_extract/cfar/every_bin_grouping.hpp>
#include <radar_extract/cfar/identity_law.hpp>
#include <radar_extract/cfar/variants.hpp>
#include <radar_extract/eval/svg_plot.hpp>
#include <radar_extract/io/staged_file.hpp>

#include "program.hpp"

namespace cfar = radar_extract::cfar;
namespace an = radar_extract::cfar::analysis;
namespace eval = radar_extract::eval;

namespace {

constexpr std::size_t n_cells = 100;
const cfar::reference_window window{5, 50};

/// Monte Carlo Pd: one Swerling I target per row at the centre, unit exponential noise.
template <class E>
double monte_carlo_pd(E estimator, double t, double snr, std::size_t trials, std::uint32_t seed) {
  const std::size_t bins = 2 * window.reach() + 3;
  const std::size_t cut = window.reach() + 1;
  radar_extract::polar_scan<float> scan(trials, bins, 1.0, 0.0);
  std::mt19937_64 rng(seed);
  std::exponential_distribution<float> noise(1.0F);
  std::exponential_distribution<double> target(1.0 / (1.0 + snr));
  for (std::size_t a = 0; a < trials; ++a) {
    for (std::size_t j = 0; j < bins; ++j) scan.at(a, j) = noise(rng);
    scan.at(a, cut) = static_cast<float>(target(rng));
  }
  const cfar::detector<E, cfar::scaled_threshold, cfar::identity_law, cfar::every_bin_grouping> d{
      .estimator = estimator,
      .threshold = {t},
      .window = window,
      .gate = {-1.0, 1e9},
      .mode = cfar::fidelity::paper};
  radar_extract::point_cloud cloud;
  d.extract(scan.view(), cloud);
  std::size_t hits = 0;
  for (const auto& p : cloud) hits += static_cast<std::size_t>(p.range_m) == cut ? 1U : 0U;
  return static_cast<double>(hits) / static_cast<double>(trials);
}

/// Writes a plot through a staged file, so a failed write leaves no truncated SVG.
void save(const eval::line_plot& plot, const std::filesystem::path& file) {
  radar_extract::io::staged_file staged(file);
  plot.save(staged.path());
  staged.commit();
}

int write_curves(const std::filesystem::path& out, double pfa, std::size_t trials, std::size_t k);

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"CFAR Pfa-vs-T and Pd-vs-SNR curves (N = 100, guard 5) as SVG"};
  std::filesystem::path out = "cfar_curves";
  double pfa = 1e-4;
  std::size_t trials = 100000;
  std::size_t k = 75;
  app.add_option("--out", out, "output folder");
  program::add_real(app, "--pfa", pfa, {.min = 0.0, .max = 1.0, .min_open = true, .max_open = true},
                    "design false-alarm probability of the Pd curves (default 1e-4)");
  // Below 100 trials the 4-sigma check of the CA Monte Carlo against theory means nothing.
  program::add_count(app, "--trials", trials,
                     {.min = 100,
                      .max = 10000000,
                      .max_reason = "13 SNR points x 4 estimators x "
                                    "trials rows; 1e7 takes minutes"},
                     "Monte Carlo trials per SNR point (default 100000)");
  program::add_count(app, "--os-k", k, {.min = 1, .max = n_cells},
                     "OS order statistic, 1-based, of the N = 100 cells (default 75)");
  return program::run("cfar_curves", app, argc, argv, 2,
                      [&] { return write_curves(out, pfa, trials, k); });
}

namespace {

int write_curves(const std::filesystem::path& out, double pfa, std::size_t trials, std::size_t k) {
  if (std::filesystem::exists(out) && !std::filesystem::is_directory(out))
    throw radar_extract::input_error("--out " + out.string(), "is a file; expected a folder");
  if (out.empty()) throw radar_extract::input_error("--out", "empty; give the output folder");
  std::error_code made;
  std::filesystem::create_directories(out, made);
  if (made)
    throw radar_extract::input_error("--out " + out.string(),
                                     "cannot create the folder: " + made.message());

  // Pfa versus T
  std::vector<double> ts;
  for (double t = 0.5; t <= 200.0; t *= 1.05) ts.push_back(t);
  std::vector<double> ca, go, so, os;
  for (const double t : ts) {
    ca.push_back(an::ca_pfa(t, n_cells));
    go.push_back(an::go_pfa(t, n_cells));
    so.push_back(an::so_pfa(t, n_cells));
    os.push_back(an::os_pfa(t, n_cells, k));
  }
  eval::line_plot pfa_plot;
  pfa_plot.title("Pfa vs T, N = 100, exponential noise")
      .x_label("T (S = T Z)")
      .y_label("Pfa")
      .x_scale(eval::axis_scale::log10)
      .y_scale(eval::axis_scale::log10)
      .y_range(1e-12, 1.0);
  pfa_plot.add_line("CA", ts, ca).add_line("GO (CAGO)", ts, go).add_line("SO (CASO)", ts, so);
  pfa_plot.add_line(fmt::format("OS k={}", k), ts, os);
  save(pfa_plot, out / "pfa_vs_t.svg");
  fmt::print("wrote {}\n", (out / "pfa_vs_t.svg").string());

  // Pd versus SNR at the design Pfa
  const double t_ca = an::ca_scale(pfa, n_cells);
  const double t_go = an::go_scale(pfa, n_cells);
  const double t_so = an::so_scale(pfa, n_cells);
  const double t_os = an::os_scale(pfa, n_cells, k);
  std::vector<double> snr_db, ca_theory, ca_mc, go_mc, so_mc, os_mc;
  bool ok = true;
  std::uint32_t seed = 1;
  for (double s = 0.0; s <= 30.0; s += 2.5) {
    const double snr = std::pow(10.0, s / 10.0);
    snr_db.push_back(s);
    const double pd = an::ca_pd_swerling1(t_ca, n_cells, snr);
    ca_theory.push_back(pd);
    ca_mc.push_back(monte_carlo_pd(cfar::cell_average{}, t_ca, snr, trials, seed++));
    go_mc.push_back(monte_carlo_pd(cfar::greatest_of{}, t_go, snr, trials, seed++));
    so_mc.push_back(monte_carlo_pd(cfar::smallest_of{}, t_so, snr, trials, seed++));
    os_mc.push_back(monte_carlo_pd(cfar::order_statistic{.k = k}, t_os, snr, trials, seed++));
    const double sigma = std::sqrt(pd * (1.0 - pd) / static_cast<double>(trials));
    if (std::abs(ca_mc.back() - pd) > 4.0 * sigma + 1e-12) {
      fmt::print(stderr, "CA Monte Carlo Pd {:.4f} at {} dB disagrees with theory {:.4f}\n",
                 ca_mc.back(), s, pd);
      ok = false;
    }
  }
  eval::line_plot pd_plot;
  pd_plot.title(fmt::format("Pd vs SNR, Swerling I, Pfa = {:g}, N = 100", pfa))
      .x_label("SNR (dB)")
      .y_label("Pd")
      .y_range(0.0, 1.0)
      .legend(eval::legend_position::bottom_right);
  pd_plot.add_line("CA theory", snr_db, ca_theory);
  const auto series = [&snr_db](std::string label, std::vector<double> y, std::string dash,
                                bool line) {
    eval::plot_series s;
    s.label = std::move(label);
    s.x = snr_db;
    s.y = std::move(y);
    s.dash = std::move(dash);
    s.line = line;
    s.markers = !line;
    return s;
  };
  pd_plot.add(series("CA Monte Carlo", ca_mc, "", false));
  pd_plot.add(series("GO Monte Carlo", go_mc, "6 3", true));
  pd_plot.add(series("SO Monte Carlo", so_mc, "2 2", true));
  pd_plot.add(series(fmt::format("OS k={} Monte Carlo", k), os_mc, "8 2 2 2", true));
  save(pd_plot, out / "pd_vs_snr.svg");
  fmt::print("wrote {}\n", (out / "pd_vs_snr.svg").string());
  return ok ? 0 : 1;
}

}  // namespace
