// SPDX-License-Identifier: BSD-3-Clause
// sim_statistics: the measurements behind the simulator's calibration targets
// (docs/simulator.md). For real scans (--real FILE_OR_DIR) and for N simulated scans spread
// over a built-in dataset's sequences it prints the per-range-band byte median / p90 / p99,
// and with --points the mean points per scan of the 13 extractors with their paper presets
// against Table I's "Avg # Points"; with --strongest, where each azimuth's strongest bins lie.
//   sim_statistics --dataset sim-F2 --scans 12 --points --real ../shared/data/boreas_rt_frame
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <radar_extract/io/navtech_png.hpp>
#include <radar_extract/sim/band_summary.hpp>
#include <radar_extract/sim/dataset.hpp>
#include <radar_extract/sim/point_count_survey.hpp>
#include <radar_extract/sim/scan_statistics.hpp>
#include <radar_extract/sim/strongest_bins.hpp>

namespace re = radar_extract;
namespace sim = radar_extract::sim;

namespace {

std::vector<std::filesystem::path> real_files(const std::string& arg) {
  std::filesystem::path p(arg);
  if (!std::filesystem::exists(p)) throw re::input_error(arg, "no such file or folder");
  if (!std::filesystem::is_directory(p)) return {p};
  if (std::filesystem::is_directory(p / "radar")) p /= "radar";
  std::vector<std::filesystem::path> out;
  for (const auto& f : std::filesystem::directory_iterator(p))
    if (f.path().extension() == ".png") out.push_back(f.path());
  std::sort(out.begin(), out.end());
  if (out.empty()) throw re::input_error(arg, "no .png scans in this folder");
  return out;
}

std::vector<sim::noise_knot> knots(const nlohmann::json& j, const std::string& where) {
  std::vector<sim::noise_knot> out;
  if (!j.is_array()) throw re::input_error(where, "expected [[range_m, level_byte], ...]");
  for (const auto& k : j) {
    if (!k.is_array() || k.size() != 2 || !k[0].is_number() || !k[1].is_number())
      throw re::input_error(where, "expected [[range_m, level_byte], ...]");
    out.push_back({k[0].get<double>(), k[1].get<double>()});
  }
  return out;
}

/// Overrides profile fields from a JSON object (calibration experiments without rebuilding):
/// numbers by field name, knot lists as [[range_m, level_byte], ...], vehicle_returns as
/// [[from_deg, to_deg, range_m, level_byte], ...]. Unknown names are errors.
void apply_profile_json(const std::string& file, sim::sensor_profile& p) {
  std::ifstream in(file);
  if (!in) throw re::input_error(file, "cannot open");
  nlohmann::json j;
  try {
    in >> j;
  } catch (const nlohmann::json::exception& e) {
    throw re::input_error(file, std::string("not valid JSON: ") + e.what());
  }
  const std::vector<std::pair<const char*, double*>> numbers = {
      {"beam_width_deg", &p.beam_width_deg},
      {"beam_sidelobe_db", &p.beam_sidelobe_db},
      {"azimuth_smear_db", &p.azimuth_smear_db},
      {"azimuth_smear_deg", &p.azimuth_smear_deg},
      {"range_lobe_m", &p.range_lobe_m},
      {"range_skirt_db", &p.range_skirt_db},
      {"range_skirt_m", &p.range_skirt_m},
      {"range_tail_db", &p.range_tail_db},
      {"range_tail_m", &p.range_tail_m},
      {"reference_byte", &p.reference_byte},
      {"range_exponent", &p.range_exponent},
      {"rolloff_start_m", &p.rolloff_start_m},
      {"rolloff_db_per_10m", &p.rolloff_db_per_10m},
      {"incidence_diffuse", &p.incidence_diffuse},
      {"incidence_specular", &p.incidence_specular},
      {"scatterer_spread_db", &p.scatterer_spread_db},
      {"ghost_threshold_byte", &p.ghost_threshold_byte},
      {"ghost_attenuation_db", &p.ghost_attenuation_db},
      {"clutter_spread_db", &p.clutter_spread_db},
      {"clutter_cell_m", &p.clutter_cell_m},
      {"noise_azimuth_spread_db", &p.noise_azimuth_spread_db},
      {"noise_correlation_m", &p.noise_correlation_m},
      {"saturation_byte", &p.saturation_byte}};
  for (const auto& [key, value] : j.items()) {
    const std::string where = file + ": " + key;
    if (key == "noise_floor") {
      p.noise_floor = knots(value, where);
    } else if (key == "clutter_floor") {
      p.clutter_floor = knots(value, where);
    } else if (key == "vehicle_returns") {
      p.vehicle_returns.clear();
      for (const auto& v : value) {
        if (!v.is_array() || v.size() != 4)
          throw re::input_error(where, "expected [[from_deg, to_deg, range_m, level_byte], ...]");
        p.vehicle_returns.push_back(
            {v[0].get<double>(), v[1].get<double>(), v[2].get<double>(), v[3].get<double>()});
      }
    } else {
      const std::string name = key;  // clang 14 cannot capture a structured binding
      const auto it = std::find_if(numbers.begin(), numbers.end(),
                                   [&](const auto& n) { return name == n.first; });
      if (it == numbers.end() || !value.is_number())
        throw re::input_error(where, "unknown profile field or not a number");
      *it->second = value.get<double>();
    }
  }
  sim::validate(p);
}

void print_bands(const std::string& label, const sim::band_summary& m,
                 const sim::band_summary* real) {
  fmt::print("{} ({} scans)\n  band      median       p90       p99\n", label, m.scans());
  const auto bands = sim::calibration_bands();
  for (std::size_t b = 0; b < bands.size(); ++b) {
    fmt::print("  {:>2.0f}-{:<3.0f} m", bands[b][0], bands[b][1]);
    for (std::size_t q = 0; q < sim::band_summary::quantiles; ++q) {
      if (real != nullptr && real->at(b, q) > 0.0)
        fmt::print(" {:5.1f}{:+4.0f}%", m.at(b, q), 100.0 * m.relative_error(*real, b, q));
      else
        fmt::print("     {:5.1f}", m.at(b, q));
    }
    fmt::print("\n");
  }
  if (real != nullptr) fmt::print("  within 15 %: {} of 12\n", m.within(*real, 0.15));
}

/// The lowest byte a z = b/255 floor passes (the K-strongest and CFEAR float rule).
template <class Extractor>
int floor_byte_of(const Extractor& x) {
  for (int b = 0; b < 256; ++b)
    if (x.passes(static_cast<double>(b))) return b;
  return 256;
}

void print_strongest(const std::string& label, const std::vector<sim::strongest_bin_summary>& s) {
  fmt::print("{}\n", label);
  for (const auto& x : s) {
    fmt::print(
        "  k {:>2}, byte >= {:>3}: azimuths with k bins {:5.1f} %, bins per azimuth {:5.2f}, "
        "share per band 2-10 / 10-20 / 20-40 / 40-80 m:",
        x.k(), x.floor_byte(), 100.0 * x.saturated_share(), x.per_azimuth());
    for (std::size_t b = 0; b < sim::calibration_bands().size(); ++b)
      fmt::print(" {:4.1f}", 100.0 * x.band_share(b));
    fmt::print(" %, occupied {} m cells per scan {:6.1f}, cells at or above the floor per band:",
               sim::strongest_bin_summary::cell_m, x.cells_per_scan());
    for (std::size_t b = 0; b < sim::calibration_bands().size(); ++b)
      fmt::print(" {:5.2f}", 100.0 * x.above_floor_share(b));
    fmt::print(" %\n");
  }
}

/// Points per scan of every extractor per calibration band and outside 2-80 m (where the
/// counts of target 1 come from; `real` may be null).
void print_band_points(const sim::point_count_survey& m, const sim::point_count_survey* real) {
  fmt::print("\npoints per scan by range (sim{}): 2-10 / 10-20 / 20-40 / 40-80 m / outside\n",
             real != nullptr ? ", then real" : "");
  const std::size_t bands = sim::calibration_bands().size();
  for (std::size_t k = 0; k < sim::paper_point_counts.size(); ++k) {
    fmt::print("  {:<9}", sim::paper_point_counts[k].extractor);
    for (std::size_t b = 0; b <= bands; ++b) fmt::print(" {:6.1f}", m.band_mean(k, b));
    if (real != nullptr) {
      fmt::print("  |");
      for (std::size_t b = 0; b <= bands; ++b) fmt::print(" {:6.1f}", real->band_mean(k, b));
    }
    fmt::print("\n");
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Byte statistics per range band and paper-preset point counts of real and "
      "simulated scans"};
  std::string dataset_name = "sim-F2", split = "testing";
  std::vector<std::string> real;
  std::size_t scans = 8;
  bool points = false;
  std::string profile_json;
  app.add_option("--dataset", dataset_name, "built-in dataset (sim-F1, sim-F2, sim-oxford, ...)");
  app.add_option("--split", split, "sequences to sample: testing, training or all");
  std::string only;
  app.add_option("--sequence", only, "sample only the sequence of this name (within the split)");
  app.add_option("--scans", scans, "simulated scans per sequence (evenly spread)");
  app.add_option("--real", real, "real scan PNG or folder of them (repeatable)");
  app.add_flag("--points", points, "also count the 13 extractors' points (paper presets)");
  bool strongest = false;
  app.add_flag("--strongest", strongest,
               "also show where each azimuth's K-strongest and CFEAR bins lie (paper presets)");
  app.add_option("--profile-json", profile_json, "override sensor profile fields (JSON object)");
  CLI11_PARSE(app, argc, argv);
  try {
    const auto d = sim::dataset(dataset_name);
    if (split != "testing" && split != "training" && split != "all")
      throw re::input_error("--split", "expected testing, training or all, got '" + split + "'");
    if (scans == 0) throw re::input_error("--scans", "must be at least 1");
    std::vector<sim::sequence_spec> specs;
    for (const auto& q : d.sequences)
      if ((split == "all" || (q.split == sim::split::testing) == (split == "testing")) &&
          (only.empty() || q.spec.name == only))
        specs.push_back(q.spec);
    if (!profile_json.empty())
      for (auto& spec : specs) apply_profile_json(profile_json, spec.sensor);
    if (specs.empty())
      throw re::input_error(
          only.empty() ? "--split" : "--sequence",
          "no " + split + " sequence " + (only.empty() ? "" : "'" + only + "' ") + "in " + d.name);
    const auto firmware = specs.front().sensor.range_resolution_m > 0.05 ? re::cfar::dataset::f1
                                                                         : re::cfar::dataset::f2;
    const auto kstrong = re::extractors::presets::kstrong(firmware);
    const auto cfear = re::extractors::presets::cfear_filter(firmware);
    const std::vector<sim::strongest_bin_summary> strongest_kinds = {
        {kstrong.k, floor_byte_of(kstrong)}, {cfear.k, floor_byte_of(cfear)}};
    sim::band_summary real_bands;
    sim::point_count_survey real_points(firmware);
    auto real_strongest = strongest_kinds;
    for (const auto& arg : real)
      for (const auto& f : real_files(arg)) {
        const auto scan = re::io::read_navtech_png(f);
        real_bands.add(scan.view());
        if (points) real_points.add(scan.view());
        if (strongest)
          for (auto& x : real_strongest) x.add(scan.view());
      }
    sim::band_summary sim_bands;
    sim::point_count_survey sim_points(firmware);
    auto sim_strongest = strongest_kinds;
    sim::simulated_scan s;
    for (const auto& spec : specs) {
      sim::sequence seq(spec);
      const std::size_t n = std::min(scans, seq.size());
      for (std::size_t k = 0; k < n; ++k) {
        seq.render(k * seq.size() / n + seq.size() / (2 * n), s);
        sim_bands.add(s.scan.view());
        if (points) sim_points.add(s.scan.view());
        if (strongest)
          for (auto& x : sim_strongest) x.add(s.scan.view());
        std::fprintf(stderr, "\r%s: scan %zu/%zu", spec.name.c_str(), k + 1, n);
      }
      std::fprintf(stderr, "\n");
    }
    if (real_bands.scans() > 0) print_bands("real", real_bands, nullptr);
    print_bands(d.name + " " + split + " (% against real)", sim_bands,
                real_bands.scans() > 0 ? &real_bands : nullptr);
    if (points) {
      fmt::print("\nmean points per scan, paper-{} presets (Table I \"Avg # Points\")\n",
                 firmware == re::cfar::dataset::f1 ? "F1" : "F2");
      fmt::print("  extractor   sim  paper  sim/paper{}\n",
                 real_bands.scans() > 0 ? "   real" : "");
      for (std::size_t k = 0; k < sim::paper_point_counts.size(); ++k) {
        const auto& p = sim::paper_point_counts[k];
        fmt::print("  {:<9} {:5.0f}  {:5.0f}  {:+7.1f}%", p.extractor, sim_points.mean(k),
                   sim::paper_points(p.extractor, firmware), 100.0 * sim_points.relative_error(k));
        if (real_bands.scans() > 0) fmt::print("  {:5.0f}", real_points.mean(k));
        fmt::print("\n");
      }
      fmt::print("  within 15 %: {} of 13\n", sim_points.within(0.15));
      print_band_points(sim_points, real_bands.scans() > 0 ? &real_points : nullptr);
    }
    if (strongest) {
      fmt::print(
          "\nthe k strongest bins per azimuth in 2-80 m (K-strongest, then CFEAR presets)\n");
      if (real_bands.scans() > 0) print_strongest("real", real_strongest);
      print_strongest(d.name + " " + split, sim_strongest);
    }
    return 0;
  } catch (const std::exception& e) {
    fmt::print(stderr, "sim_statistics: {}\n", e.what());
    return 2;
  }
}
