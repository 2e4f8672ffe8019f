// SPDX-License-Identifier: BSD-3-Clause
// Every extractor x both paper presets x both fidelities (52 rows), each next to its plain
// reference port measured in the same run (CFEAR's paper fidelity has no port), on the 11 real
// Oxford scans of oxford_tiny (one scan per iteration, in turn). The fast side goes through the
// registry, as a program's user would; the reference side is the plain port the equality tests
// prove equal, configured from the same resolved preset. Each row first checks that both sides give
// the same number of points, so a row that times different work stops the run. Without the shared
// data a seeded synthetic scan of the same size is used and a note is printed.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <fmt/core.h>

#include <radar_extract/extractors/presets.hpp>
#include <radar_extract/extractors/registry.hpp>
#include <radar_extract/io/navtech_png.hpp>

#include "cfar/reference/as_coded.hpp"
#include "cfar/reference/paper.hpp"
#include "cfar/reference/scans.hpp"
#include "extractors/reference/cen2018.hpp"
#include "extractors/reference/cen2019.hpp"
#include "extractors/reference/cfear.hpp"
#include "extractors/reference/k_strongest.hpp"
#include "support/data_files.hpp"

namespace rx = radar_extract;
namespace ex = rx::extractors;
namespace coded = rx::test::as_coded;
namespace paper = rx::test::paper;

namespace {

using scan_list = std::vector<rx::polar_scan<std::uint8_t>>;

const scan_list& scans() {
  static const scan_list all = [] {
    const auto dir = rx::test::data_root() / "oxford_tiny" / "radar";
    const auto files = rx::test::sorted_png_files(dir);
    scan_list out;
    for (const auto& f : files) out.push_back(rx::io::read_navtech_png(f));
    if (out.empty()) {
      fmt::print("all_rows_benchmark: NOTE real data not found under {}; synthetic scan\n",
                 dir.string());
      out.push_back(rx::test::radar_like_scan(400, 3768, 0.0432, 0.0, 1U));
    } else {
      fmt::print("all_rows_benchmark: {} real Oxford scans from {}\n", out.size(), dir.string());
    }
    return out;
  }();
  return all;
}

/// One resolved preset: its values by key, as the registry prints them.
class preset_values {
 public:
  preset_values(const std::string& name, const std::string& preset, const std::string& mode)
      : values_(ex::registry::builtin().resolve(name, preset, {{"fidelity", mode}})) {}

  [[nodiscard]] double real(const std::string& key) const { return std::stod(text(key)); }
  [[nodiscard]] std::size_t count(const std::string& key) const {
    return static_cast<std::size_t>(std::stoull(text(key)));
  }
  [[nodiscard]] bool flag(const std::string& key) const { return text(key) == "true"; }
  [[nodiscard]] bool has(const std::string& key) const {
    return std::any_of(values_.begin(), values_.end(),
                       [&](const auto& kv) { return kv.first == key; });
  }

 private:
  [[nodiscard]] const std::string& text(const std::string& key) const {
    for (const auto& [k, v] : values_)
      if (k == key) return v;
    throw std::runtime_error("preset has no parameter " + key);
  }
  ex::parameter_map values_;
};

/// The reference port of a row: a function of one scan (empty where no port exists).
using reference_run = std::function<rx::point_cloud(const rx::polar_scan_view<std::uint8_t>&)>;

struct cfar_kinds {
  coded::kind as_coded;
  paper::kind paper;
};

bool cfar_kind_of(const std::string& name, cfar_kinds& out) {
  static const std::vector<std::pair<std::string, cfar_kinds>> kinds = {
      {"ca", {coded::kind::ca, paper::kind::ca}},
      {"cago", {coded::kind::cago, paper::kind::cago}},
      {"caso", {coded::kind::caso, paper::kind::caso}},
      {"is", {coded::kind::is, paper::kind::is}},
      {"vi", {coded::kind::vi, paper::kind::vi}},
      {"os", {coded::kind::os, paper::kind::os}},
      {"tm", {coded::kind::tm, paper::kind::tm}},
      {"msca", {coded::kind::msca, paper::kind::msca}},
      {"bfar", {coded::kind::bfar, paper::kind::bfar}}};
  for (const auto& [n, k] : kinds)
    if (n == name) {
      out = k;
      return true;
    }
  return false;
}

reference_run cfar_reference(const cfar_kinds& k, const preset_values& v, bool as_coded) {
  if (as_coded) {
    coded::params p;
    p.minr = v.real("min_range");
    p.maxr = v.real("max_range");
    p.width = static_cast<int>(v.count("width"));
    p.guard = static_cast<int>(v.count("guard"));
    p.threshold = v.real("threshold");
    if (v.has("static_threshold")) p.static_threshold = v.real("static_threshold");
    if (v.has("k")) p.kstat = static_cast<int>(v.count("k"));
    if (v.has("n1")) p.n1 = static_cast<int>(v.count("n1"));
    if (v.has("m")) p.m = static_cast<int>(v.count("m"));
    if (v.has("alpha")) p.alpha = v.real("alpha");
    if (v.has("n_ti")) p.n_ti = static_cast<int>(v.count("n_ti"));
    if (v.has("k_vi")) p.k_vi = v.real("k_vi");
    if (v.has("k_mr")) p.k_mr = v.real("k_mr");
    return [k, p](const auto& s) { return coded::run(k.as_coded, p, s); };
  }
  paper::params p;
  p.minr = v.real("min_range");
  p.maxr = v.real("max_range");
  p.cells = v.count("cells");
  p.guard = v.count("guard");
  p.t = v.real("threshold");
  if (v.has("offset_db")) p.b_db = v.real("offset_db");
  if (v.has("k")) p.k = v.count("k");
  if (v.has("n1")) p.n1 = v.count("n1");
  if (v.has("n2")) p.n2 = v.count("n2");
  if (v.has("m")) p.m = v.count("m");
  if (v.has("alpha")) p.alpha = v.real("alpha");
  if (v.has("interferers")) p.interferers = v.count("interferers");
  if (v.has("literal")) p.literal = v.flag("literal");
  if (v.has("k_vi")) p.k_vi = v.real("k_vi");
  if (v.has("k_mr")) p.k_mr = v.real("k_mr");
  return [k, p](const auto& s) { return paper::run(k.paper, p, s); };
}

reference_run other_reference(const std::string& name, const std::string& preset,
                              ex::fidelity mode) {
  const auto d = preset == "paper-F1" ? rx::cfar::dataset::f1 : rx::cfar::dataset::f2;
  if (name == "kstrong") {
    auto x = ex::presets::kstrong(d);
    x.mode = mode;
    return [x](const auto& s) { return rx::test::reference::k_strongest(s, x, false); };
  }
  if (name == "cen2018") {
    auto x = ex::presets::c18(d);
    x.mode = mode;
    return [x](const auto& s) { return rx::test::reference::cen2018(s, x); };
  }
  if (name == "cen2019") {
    auto x = ex::presets::c19(d);
    x.mode = mode;
    return [x](const auto& s) { return rx::test::reference::cen2019(s, x); };
  }
  if (name == "cfear") {
    if (mode == ex::fidelity::paper) return {};  // the CFEAR port is of the code only
    auto x = ex::presets::cfear_filter(d);
    x.mode = mode;
    return [x](const auto& s) { return rx::test::reference::cfear(s, x); };
  }
  throw std::runtime_error("no reference port for " + name);
}

/// Runs `f` on the scans in turn, one per iteration; reports the mean points per scan.
template <class F>
void time_scans(benchmark::State& state, F&& f) {
  const auto& all = scans();
  std::size_t next = 0, points = 0, runs = 0;
  for (auto _ : state) {
    auto cloud = f(all[next].view());
    next = next + 1 == all.size() ? 0 : next + 1;
    points += cloud.size();
    ++runs;
    benchmark::DoNotOptimize(cloud.points.data());
  }
  state.counters["points"] =
      runs == 0 ? 0.0 : static_cast<double>(points) / static_cast<double>(runs);
}

/// Stops the run unless both sides of a row give the same number of points on every scan, so
/// that no row times different work (checked once per row, before its first timing).
void check_row(const std::string& row, const ex::any_extractor& fast,
               const reference_run& reference) {
  for (const auto& s : scans()) {
    const std::size_t a = rx::extract(fast, s.view()).size();
    const std::size_t b = reference(s.view()).size();
    if (a != b) {
      fmt::print(stderr, "all_rows_benchmark: {}: {} points, reference {}\n", row, a, b);
      std::exit(1);
    }
  }
}

/// Registers the fast and the reference benchmark of every row.
void register_rows() {
  const auto& reg = ex::registry::builtin();
  for (const auto& name : reg.names()) {
    for (const std::string preset : {"paper-F1", "paper-F2"}) {
      for (const std::string mode : {"as_coded", "paper"}) {
        const preset_values values(name, preset, mode);
        cfar_kinds kinds{};
        const reference_run reference =
            cfar_kind_of(name, kinds) ? cfar_reference(kinds, values, mode == "as_coded")
                                      : other_reference(name, preset,
                                                        mode == "as_coded" ? ex::fidelity::as_coded
                                                                           : ex::fidelity::paper);
        const ex::any_extractor fast = ex::make_extractor(name, preset, {{"fidelity", mode}});
        const std::string row = name + "/" + preset + "/" + mode;
        auto checked = std::make_shared<bool>(false);
        benchmark::RegisterBenchmark(("fast/" + row).c_str(), [row, fast, reference,
                                                               checked](benchmark::State& st) {
          if (!*checked && reference) check_row(row, fast, reference);
          *checked = true;
          time_scans(st, [&](const auto& v) { return rx::extract(fast, v); });
        })->Unit(benchmark::kMillisecond);
        if (!reference) continue;
        benchmark::RegisterBenchmark(("plain/" + row).c_str(), [reference](benchmark::State& st) {
          time_scans(st, reference);
        })->Unit(benchmark::kMillisecond);
      }
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  register_rows();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
