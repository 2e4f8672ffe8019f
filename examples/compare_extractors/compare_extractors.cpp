// SPDX-License-Identifier: BSD-3-Clause
// compare_extractors: the paper's study ("The Finer Points", Table I) as one job.
//
//   compare_extractors [--dataset sim-F1,sim-F2|oxford:DIR|boreas:DIR|radiate:DIR,...]
//                      [--extractors all|a,b,...]
//                      [--preset auto|paper-F1|paper-F2|defaults] [--param NAME.KEY=VALUE ...]
//                      [--param icp.KEY=VALUE ...]
//                      [--split testing|training|all] [--max-frames N] [--threads N]
//                      [--tune [--ranges FILE] [--train-dataset D,...]] [--out DIR]
//   compare_extractors ... --slurm DIR [--partition P --time MIN --mem MB --cpus-per-task N
//                      --units-per-task N]; then --status DIR, --merge DIR (docs/cluster.md)
//
// With no arguments: all 13 extractors with the paper's presets over the testing sequences
// of sim-F1 and sim-F2, one table per firmware with Table I beside ours. Work units
// (extractor, parameters, sequence) run in parallel on every core; each sequence's scans are
// produced once and shared; every finished unit is stored in DIR/units, so an interrupted
// run resumes. Writes DIR/report.{md,csv,json,html} and the pictures (docs/study.md).
#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <radar_extract/eval/coarse_to_fine.hpp>
#include <radar_extract/eval/detail/svg.hpp>
#include <radar_extract/eval/result_store.hpp>
#include <radar_extract/eval/tuning_sweep.hpp>
#include <radar_extract/extractors/registry.hpp>
#include <radar_extract/io/dataset_spec.hpp>
#include <radar_extract/io/output_paths.hpp>
#include <radar_extract/odometry/settings_parameters.hpp>

#include "code_fingerprint.hpp"
#include "io_parameters.hpp"
#include "program.hpp"
#include "study_odometry.hpp"
#include "study_report.hpp"
#include "study_run.hpp"
#include "study_runner.hpp"
#include "study_sources.hpp"

#ifndef RADAR_EXTRACT_TUNING_RANGES
#define RADAR_EXTRACT_TUNING_RANGES "tuning_ranges.json"
#endif

namespace eval = radar_extract::eval;
namespace ex = radar_extract::extractors;
using json = nlohmann::json;

namespace {

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= s.size()) {
    const std::size_t end = s.find(',', start);
    std::string item = s.substr(start, end == std::string::npos ? std::string::npos : end - start);
    if (!item.empty()) out.push_back(std::move(item));
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return out;
}

std::string join(const ex::parameter_map& kv) {
  std::string s;
  for (const auto& [k, v] : kv) s += (s.empty() ? "" : ",") + k + "=" + v;
  return s;
}

/// The study's settings shared by every unit.
struct options {
  std::string preset = "auto";
  std::map<std::string, ex::parameter_map> params;  ///< --param, per extractor
  study::odometry_settings icp;                     ///< --param icp.*, every unit's odometry
  std::size_t max_frames = 0;
  bool extraction_only = false;
};

/// The unit of `extractor` on `source` with extra parameters `extra` (tuning) after --param.
study::unit_plan make_plan(const std::string& extractor, const study::sequence_source& source,
                           const options& opt, const ex::parameter_map& extra,
                           std::map<const study::sequence_source*, std::string>& fingerprints) {
  study::unit_plan p;
  p.preset = opt.preset == "auto" ? source.auto_preset() : opt.preset;
  p.parameters = opt.params.count(extractor) ? opt.params.at(extractor) : ex::parameter_map{};
  p.parameters.insert(p.parameters.end(), extra.begin(), extra.end());
  p.source = &source;
  p.frames = opt.max_frames ? std::min(opt.max_frames, source.size()) : source.size();
  p.extraction_only = opt.extraction_only;
  p.icp = opt.icp;
  p.unit.extractor = extractor;
  p.unit.parameters = join(ex::registry::builtin().resolve(extractor, p.preset, p.parameters));
  p.unit.sequence = source.name();
  p.unit.code_version = study::code_fingerprint();
  auto& fp = fingerprints[&source];
  if (fp.empty()) fp = source.fingerprint(p.frames);
  p.unit.dataset_version =
      fp +
      (opt.extraction_only ? ";extraction-only" : ";odometry=" + study::odometry_version(opt.icp));
  return p;
}

/// What the report shows as "Parameters": the preset plus any override.
std::string shown_parameters(const std::string& preset, const ex::parameter_map& params) {
  std::string s = preset;
  for (const auto& [k, v] : params) s += " " + k + "=" + v;
  return s;
}

/// One extractor's tuning ranges: axes over its Table I parameters.
struct extractor_ranges {
  std::string extractor;
  std::vector<eval::tuning_axis> axes;
};

/// Reads the ranges file: { "F1": { "ca": { "threshold": {"coarse": [...], "fine": 5,
/// "integer": false} , ... }, ... }, "F2": {...} }.
std::vector<extractor_ranges> read_ranges(const std::filesystem::path& file,
                                          const std::string& firmware,
                                          const std::vector<std::string>& extractors) {
  std::ifstream in(file);
  if (!in) throw radar_extract::input_error(file.string(), "cannot open the tuning ranges");
  json j;
  try {
    in >> j;
  } catch (const std::exception& e) {
    throw radar_extract::input_error(file.string(), std::string("not valid JSON: ") + e.what());
  }
  const std::string fw = firmware.empty() ? "F2" : firmware;
  if (!j.contains(fw))
    throw radar_extract::input_error(file.string(), "no ranges for firmware " + fw);
  std::vector<extractor_ranges> out;
  for (const auto& name : extractors) {
    if (!j[fw].contains(name))
      throw radar_extract::input_error(file.string() + ": " + fw + "." + name, "no ranges");
    extractor_ranges r{name, {}};
    for (const auto& [param, spec] : j[fw][name].items()) {
      const std::string where = file.string() + ": " + fw + "." + name + "." + param;
      if (!spec.contains("coarse") || !spec["coarse"].is_array() || spec["coarse"].empty())
        throw radar_extract::input_error(where, "needs a non-empty 'coarse' array");
      eval::tuning_axis a;
      a.name = param;
      for (const auto& v : spec["coarse"]) {
        if (!v.is_number())
          throw radar_extract::input_error(where, "coarse values must be numbers");
        a.coarse.push_back(v.get<double>());
      }
      if (!std::is_sorted(a.coarse.begin(), a.coarse.end()))
        throw radar_extract::input_error(where, "coarse values must be ascending");
      a.fine_count = spec.value("fine", std::size_t{5});
      a.integer = spec.value("integer", false);
      r.axes.push_back(std::move(a));
    }
    out.push_back(std::move(r));
  }
  return out;
}

ex::parameter_map to_parameters(const eval::parameter_point& p,
                                std::span<const eval::tuning_axis> axes) {
  ex::parameter_map m;
  for (std::size_t i = 0; i < p.names.size(); ++i) {
    char buf[32];
    const bool integer = i < axes.size() && axes[i].integer;
    if (integer)
      std::snprintf(buf, sizeof buf, "%lld", static_cast<long long>(std::llround(p.values[i])));
    else
      std::snprintf(buf, sizeof buf, "%.6g", p.values[i]);
    m.emplace_back(p.names[i], buf);
  }
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"The paper's extractor study (Table I) through radar odometry, on every core"};
  std::string datasets = "sim-F1,sim-F2", extractor_list = "all", split = "testing";
  std::string out_dir = "out/study", ranges_file = RADAR_EXTRACT_TUNING_RANGES, train_datasets;
  std::vector<std::string> params;
  std::size_t threads = 0, figure_scan = 20;
  bool quiet = false, tune = false;
  options opt;
  app.add_option("--dataset", datasets,
                 "comma-separated: sim-F1, sim-F2, sim-F1-short, sim-F2-short, sim-oxford "
                 "(/SEQUENCE for one), or oxford:DIR, boreas:DIR, radiate:DIR (a sequence "
                 "folder or a folder of them)");
  app.add_option("--extractors", extractor_list, "comma-separated registry names, or 'all'");
  app.add_option("--preset", opt.preset,
                 "auto (paper-F1/F2 from each sequence's firmware), paper-F1, paper-F2, defaults");
  app.add_option("--param", params,
                 "NAME.KEY=VALUE: a parameter of one extractor, icp.KEY=VALUE an odometry "
                 "setting of every unit (the odometry program's keys, listed below), or "
                 "io.range_resolution / io.range_offset for recorded scans (repeatable)");
  app.footer("Odometry settings (--param icp.KEY=VALUE):\n" +
             radar_extract::odometry::settings_help("icp."));
  app.add_option("--split", split, "simulated datasets: testing, training or all")
      ->check(CLI::IsMember({"testing", "training", "all"}));
  program::add_count(app, "--max-frames", opt.max_frames, radar_extract::any_count,
                     "stop each sequence after this many scans (0 = all)");
  program::add_count(app, "--threads", threads, program::thread_count,
                     "worker threads (0 = every core)");
  app.add_option("--out", out_dir, "report folder (unit results in DIR/units)");
  program::add_count(app, "--figure-scan", figure_scan, radar_extract::any_count,
                     "scan index shown in the Figure 1 pictures");
  app.add_flag("--tune", tune,
               "the paper's tuning: coarse then fine grid on the training sequences, scored by "
               "mean ATE; the chosen parameters then run on the testing sequences");
  app.add_option("--ranges", ranges_file, "tuning ranges (JSON)");
  app.add_option("--train-dataset", train_datasets,
                 "tuning sequences, one entry per --dataset entry (default: each built-in "
                 "dataset's training split)");
  app.add_flag("--quiet", quiet, "no progress bar");
  app.add_flag("--no-odometry", opt.extraction_only,
               "extraction only: runtime and points, no drift");
  study::slurm_options slurm;
  std::string merge_dir, status_dir, task_dir;
  study::add_slurm_options(app, slurm, merge_dir, status_dir, task_dir);
  study::command_line command(argc, argv);  // --merge/--status DIR: the saved study arguments
  return program::run("compare_extractors", app, command.argc(), command.argv(), 1, [&] {
    command.rethrow_load_error();
    study::finish_slurm_options(slurm, merge_dir, status_dir, task_dir, argc, argv);
    if (slurm.mode != study::run_mode::local) out_dir = slurm.dir;
    const auto& reg = ex::registry::builtin();
    const std::vector<std::string> names =
        extractor_list == "all" ? reg.names() : split_list(extractor_list);
    if (names.empty())
      throw radar_extract::input_error(
          "--extractors '" + extractor_list + "'",
          "names no extractor; give 'all' or some of: " + ex::join_names(reg.names()));
    for (std::size_t i = 0; i < names.size(); ++i)
      if (std::find(names.begin(), names.begin() + static_cast<std::ptrdiff_t>(i), names[i]) !=
          names.begin() + static_cast<std::ptrdiff_t>(i))
        throw radar_extract::input_error("--extractors " + extractor_list,
                                         "names '" + names[i] + "' twice");
    for (const auto& n : names) (void)reg.entry(n);
    radar_extract::io::recorded_options io_overrides;
    std::string given_icp;  // the --param icp.* as given
    for (const auto& p : params) {
      const auto dot = p.find('.'), eq = p.find('=');
      if (dot == std::string::npos || eq == std::string::npos || dot > eq)
        throw radar_extract::input_error("--param " + p, "expected NAME.KEY=VALUE");
      if (p.substr(0, dot) == "io") {  // the recorded scans' range, as odometry's io.*
        program::apply_io_parameter(io_overrides, p.substr(dot + 1, eq - dot - 1),
                                    p.substr(eq + 1));
        continue;
      }
      if (p.substr(0, dot) == "icp") {  // every unit's odometry, as odometry's icp.*
        study::apply_odometry_parameter(opt.icp, p.substr(dot + 1, eq - dot - 1), p.substr(eq + 1));
        given_icp += (given_icp.empty() ? "" : " ") + p;
        continue;
      }
      opt.params[p.substr(0, dot)].emplace_back(p.substr(dot + 1, eq - dot - 1), p.substr(eq + 1));
    }
    for (const auto& [n, kv] : opt.params)
      if (std::find(names.begin(), names.end(), n) == names.end())
        throw radar_extract::input_error("--param " + n + ".*",
                                         "extractor '" + n + "' is not being run");
    study::validate_odometry_settings(opt.icp);
    if (!given_icp.empty() && opt.extraction_only)
      throw radar_extract::input_error("--param " + given_icp,
                                       "odometry settings need the odometry (drop --no-odometry)");
    // What the report says of the odometry (the unit keys hold the same settings).
    const std::string changed_icp = study::changed_odometry_text(opt.icp);
    const std::string odometry_line =
        opt.extraction_only ? "Odometry: none (extraction only)."
        : changed_icp.empty()
            ? "Odometry: CT-ICP with its default settings."
            : "Odometry: CT-ICP, settings changed from the defaults: " + changed_icp + ".";
    if (tune && opt.extraction_only)
      throw radar_extract::input_error("--tune", "needs the odometry (drop --no-odometry)");

    // ---- sequences, grouped into one table per (dataset, firmware)
    const auto dataset_list = split_list(datasets);
    std::vector<std::unique_ptr<study::sequence_source>> sources;
    for (const auto& d : dataset_list)
      for (auto& s : study::open_dataset(d, split, io_overrides)) sources.push_back(std::move(s));
    std::vector<std::unique_ptr<study::sequence_source>> training;
    if (tune) {
      const auto train_list = train_datasets.empty() ? dataset_list : split_list(train_datasets);
      for (const auto& d : train_list) {
        if (study::is_recorded(d) && train_datasets.empty())
          throw radar_extract::input_error("--tune on " + d,
                                           "give the training sequences with --train-dataset");
        for (auto& s :
             study::open_dataset(d, study::is_recorded(d) ? "all" : "training", io_overrides))
          training.push_back(std::move(s));
      }
    }
    for (const auto& n : names)
      for (const auto& s : sources)
        (void)reg.make(n, opt.preset == "auto" ? s->auto_preset() : opt.preset,
                       opt.params.count(n) ? opt.params.at(n) : ex::parameter_map{});

    // The report never goes into a recorded sequence's folder: its figure PNGs would join the
    // scans there (io::check_output_paths, as the other programs; checked on a file of it).
    std::vector<radar_extract::io::named_path> recorded_inputs;
    for (const auto& [option, list] : {std::pair{"--dataset", dataset_list},
                                       std::pair{"--train-dataset", split_list(train_datasets)}})
      for (const auto& d : list)
        if (study::is_recorded(d))
          recorded_inputs.push_back({option, radar_extract::io::parse_dataset_spec(d).folder});
    radar_extract::io::check_output_paths(
        recorded_inputs, {{slurm.mode == study::run_mode::local ? "--out" : "the study folder",
                           std::filesystem::path(out_dir) / "report.md"}});
    std::error_code made;
    std::filesystem::create_directories(out_dir, made);
    if (made)
      throw radar_extract::input_error(
          (slurm.mode == study::run_mode::local ? "--out " : "the study folder ") + out_dir,
          "cannot create the folder: " + made.message());
    const std::filesystem::path out = out_dir;
    const eval::result_store store(out / "units");
    study::study_runner runner(slurm, store, threads, quiet);  // here, or as Slurm array tasks
    std::map<const study::sequence_source*, std::string> fingerprints;
    fmt::print("compare_extractors: {} extractor(s), {} testing sequence(s) of {}{}\n",
               names.size(), sources.size(), datasets, tune ? ", tuning on the training ones" : "");
    fmt::print("{}\n", odometry_line);
    std::fflush(stdout);  // before the progress bar on stderr
    fmt::print(stderr, "study: units stored in {} under code fingerprint {}\n",
               store.folder().string(), study::code_fingerprint());

    // ---- tuning: per (firmware, extractor) the chosen parameters
    std::map<std::pair<std::string, std::string>, ex::parameter_map> tuned;
    struct tuning_row {
      std::string firmware, extractor, parameters;
      double training_ate;
      std::size_t points;
    };
    std::vector<tuning_row> tuning_rows;
    if (tune) {
      std::vector<std::string> firmwares;
      for (const auto& s : training)
        if (std::find(firmwares.begin(), firmwares.end(), s->firmware()) == firmwares.end())
          firmwares.push_back(s->firmware());
      // One job per (firmware, extractor); all coarse units run as one stage, then all fine.
      struct tuning_job {
        std::string firmware;
        extractor_ranges ranges;
        std::vector<const study::sequence_source*> train;
        eval::sweep_result best_stage;
        std::vector<eval::parameter_point> tried;
        std::vector<double> tried_scores;
      };
      std::vector<tuning_job> jobs;
      for (const auto& fw : firmwares) {
        std::vector<const study::sequence_source*> train;
        for (const auto& s : training)
          if (s->firmware() == fw) train.push_back(s.get());
        for (auto& r : read_ranges(ranges_file, fw, names))
          jobs.push_back({fw, std::move(r), train, {}, {}, {}});
      }
      for (int stage = 0; stage < 2; ++stage) {
        std::vector<std::vector<eval::parameter_axis>> axes;
        std::vector<study::unit_plan> plans;
        for (const auto& j : jobs) {
          axes.push_back(stage == 0 ? eval::coarse_axes(j.ranges.axes)
                                    : eval::fine_axes(j.ranges.axes, j.best_stage.best_point()));
          for (const auto& p : eval::grid_points(axes.back()))
            for (const auto* s : j.train)
              plans.push_back(make_plan(j.ranges.extractor, *s, opt,
                                        to_parameters(p, j.ranges.axes), fingerprints));
        }
        const auto results = runner.run(static_cast<std::size_t>(stage) + 1, plans,
                                        stage == 0 ? "tune coarse" : "tune fine");
        if (!runner.proceed()) return runner.finish();
        std::size_t offset = 0;  // the first result of job j
        for (std::size_t jn = 0; jn < jobs.size(); ++jn) {
          auto& j = jobs[jn];
          const auto points = eval::grid_points(axes[jn]);
          std::map<std::string, double> score;  // mean ATE over the training sequences
          for (std::size_t k = 0; k < points.size(); ++k) {
            std::vector<double> ate;
            for (std::size_t q = 0; q < j.train.size(); ++q) {
              const auto f = study::figures_of(results[offset + k * j.train.size() + q], true);
              ate.push_back(f.kitti.empty() ? std::numeric_limits<double>::quiet_NaN()
                                            : f.kitti.translation_percent());
            }
            double sum = 0;
            bool ok = true;
            for (const double a : ate) {
              ok = ok && std::isfinite(a);
              sum += a;
            }
            score[points[k].to_string()] = ok ? sum / static_cast<double>(ate.size())
                                              : std::numeric_limits<double>::quiet_NaN();
          }
          offset += points.size() * j.train.size();
          j.best_stage = eval::grid_sweep(
              axes[jn], [&](const eval::parameter_point& p) { return score.at(p.to_string()); });
          for (std::size_t k = 0; k < j.best_stage.points.size(); ++k) {
            j.tried.push_back(j.best_stage.points[k]);
            j.tried_scores.push_back(j.best_stage.scores[k]);
          }
          const std::string csv_name =
              j.firmware + "_" + j.ranges.extractor + (stage == 0 ? "_coarse" : "_fine") + ".csv";
          eval::detail::write_text_file(out / ("tuning_" + csv_name),
                                        j.best_stage.to_csv("mean_ate_percent"));
        }
      }
      for (const auto& j : jobs) {
        const std::string& fw = j.firmware;
        const auto& r = j.ranges;
        const auto& tried = j.tried;
        const auto& tried_scores = j.tried_scores;
        // the chosen point: the lowest mean ATE over both stages (ties: the first tried)
        std::size_t pick = tried.size();
        for (std::size_t k = 0; k < tried.size(); ++k)
          if (std::isfinite(tried_scores[k]) &&
              (pick == tried.size() || tried_scores[k] < tried_scores[pick]))
            pick = k;
        if (pick == tried.size())
          throw radar_extract::input_error("--tune " + r.extractor,
                                           "no grid point gave a finite ATE on " + fw);
        tuned[{fw, r.extractor}] = to_parameters(tried[pick], r.axes);
        tuning_rows.push_back(
            {fw, r.extractor, join(tuned[{fw, r.extractor}]), tried_scores[pick], tried.size()});
        fmt::print("tuned {} {}: {} (mean training ATE {:.3f} %, {} grid points)\n", fw,
                   r.extractor, join(tuned[{fw, r.extractor}]), tried_scores[pick], tried.size());
      }
    }

    // ---- the testing units: paper presets, and the tuned parameters when tuning
    std::vector<study::unit_plan> plans;
    std::vector<std::string> variants{"paper"};
    if (tune) variants.push_back("tuned");
    for (const auto& variant : variants)
      for (const auto& s : sources)
        for (const auto& n : names) {
          ex::parameter_map extra;
          if (variant == "tuned") {
            const auto it = tuned.find({s->firmware(), n});
            if (it == tuned.end())
              throw radar_extract::input_error(
                  "--tune", "no tuned parameters for " + n + " on firmware " + s->firmware());
            extra = it->second;
          }
          plans.push_back(make_plan(n, *s, opt, extra, fingerprints));
        }
    const auto t0 = std::chrono::steady_clock::now();
    const auto results = runner.run(tune ? 3 : 1, plans, "study");
    if (!runner.proceed() || !runner.writes_report()) return runner.finish();
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    // ---- tables, one per (variant, dataset, firmware)
    std::string md =
        "# Extractor study\n\nKITTI metric, pyboreas planar flavour (lengths 100..800 m, "
        "step 4 scans), mean over the testing sequences; runtime: extraction only, ms "
        "per scan (measured while the units ran in parallel); points per scan as "
        "extracted (before the odometry's own gating). \"Paper\": Table I of The Finer "
        "Points (Boreas). " +
        odometry_line + "\n\n";
    std::string csv;
    json report = json::object();
    report["odometry"] = {{"method", opt.extraction_only ? "none" : "ct_icp"},
                          {"changed_settings", json::object()}};
    for (const auto& [k, v] : study::changed_odometry_settings(opt.icp))
      report["odometry"]["changed_settings"][k] = v;
    report["datasets"] = json::array();
    eval::html_report html("Extractor study: " + datasets);
    html.paragraph(odometry_line);
    std::size_t unit = 0;
    std::map<std::tuple<std::string, std::string, std::string>, double> test_ate;
    for (const auto& variant : variants) {
      std::vector<study::firmware_table> tables;
      for (const auto& s : sources) {
        const std::string tname =
            s->dataset() +
            (study::is_recorded(s->dataset()) && !s->firmware().empty() ? " " + s->firmware() : "");
        auto it = std::find_if(tables.begin(), tables.end(),
                               [&](const study::firmware_table& t) { return t.name == tname; });
        if (it == tables.end()) {
          tables.push_back({tname, s->firmware(), {}, names, {}, {}, !opt.extraction_only});
          it = tables.end() - 1;
          it->figures.resize(names.size());
          for (const auto& n : names) {
            const std::string preset = opt.preset == "auto" ? s->auto_preset() : opt.preset;
            ex::parameter_map shown = opt.params.count(n) ? opt.params.at(n) : ex::parameter_map{};
            if (variant == "tuned") {
              const auto& t = tuned.at({s->firmware(), n});
              shown.insert(shown.end(), t.begin(), t.end());
            }
            it->parameters.push_back(variant == "tuned" ? "tuned: " + join(shown)
                                                        : shown_parameters(preset, shown));
          }
        }
        it->sequences.push_back(s.get());
        for (std::size_t e = 0; e < names.size(); ++e, ++unit)
          it->figures[e].push_back(study::figures_of(results[unit], !opt.extraction_only));
      }
      for (const auto& ft : tables) {
        const auto table = ft.table();
        for (const auto& row : table.rows())
          test_ate[{variant, ft.firmware, row.extractor}] = row.mean_t_percent();
        // A table pasted elsewhere keeps the odometry settings it was computed with.
        const std::string title = ft.name + (variant == "tuned" ? " (tuned parameters)" : "") +
                                  (changed_icp.empty() ? "" : " (odometry " + changed_icp + ")");
        const std::string tmd = study::paper_markdown(ft, table);
        const std::string rho = study::spearman_line(ft, table);
        fmt::print("\n## {}\n\n{}\n{}", title, tmd, rho);
        md += "## " + title + "\n\n" + tmd + "\n" + rho + "\n";
        csv += table.to_csv(csv.empty());
        html.heading(title).markdown_table(tmd);
        if (!rho.empty()) html.paragraph(rho);

        // pictures
        const std::string stem = (variant == "tuned" ? "tuned_" : "") + [&] {
          std::string n = ft.name;
          for (char& c : n)
            if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-') c = '_';
          return n;
        }();
        json jt;
        jt["name"] = title;
        jt["firmware"] = ft.firmware;
        jt["parameters"] = variant;
        jt["spearman_ate_vs_paper"] = ft.spearman_ate(table);
        jt["extractors"] = json::array();
        for (std::size_t e = 0; e < names.size(); ++e) {
          const auto& row = table.rows()[e];
          json je;
          je["extractor"] = names[e];
          je["parameters"] = ft.parameters[e];
          je["translation_error_percent"] = row.mean_t_percent();
          je["rotation_error_deg_per_m"] = row.mean_r_milli_deg_m() / 1000.0;
          je["runtime_ms"] = row.runtime_ms.mean;
          je["points_per_scan"] = row.points.mean;
          je["flagged_scans"] = row.flagged_scans;
          if (const auto p = eval::paper_result_of(ft.firmware, names[e]))
            je["paper"] = {{"parameters", std::string(p->parameters)},
                           {"translation_error_percent", p->ate_percent},
                           {"rotation_error_deg_per_m", p->are_milli_deg_m / 1000.0},
                           {"runtime_ms", p->runtime_ms},
                           {"points_per_scan", p->points}};
          je["sequences"] = json::array();
          for (std::size_t q = 0; q < ft.sequences.size(); ++q) {
            const auto& f = ft.figures[e][q];
            je["sequences"].push_back({{"sequence", ft.sequences[q]->name()},
                                       {"translation_error_percent", row.t_percent[q]},
                                       {"rotation_error_deg_per_m", row.r_milli_deg_m[q] / 1000.0},
                                       {"runtime_ms", f.runtime_ms.mean},
                                       {"points_per_scan", f.points.mean},
                                       {"flagged_scans", f.flagged}});
          }
          jt["extractors"].push_back(je);
        }
        report["datasets"].push_back(jt);

        if (!eval::paper_table_one(ft.firmware).empty() && ft.odometry) {
          eval::bar_chart c;
          std::vector<double> ours, paper;
          for (const auto& r : table.rows()) {
            ours.push_back(r.mean_t_percent());
            const auto p = eval::paper_result_of(ft.firmware, r.extractor);
            paper.push_back(p ? p->ate_percent : std::numeric_limits<double>::quiet_NaN());
          }
          c.title(title + ": ATE, ours beside the paper's Table I")
              .y_label("ATE [%]")
              .categories(names);
          c.add({.label = "ours (" + ft.name + ")", .values = ours, .errors = {}, .colour = {}});
          c.add({.label = "paper (Boreas " + ft.firmware + ")",
                 .values = paper,
                 .errors = {},
                 .colour = {}});
          c.save(out / (stem + "_ate.svg"));
          html.image(stem + "_ate.svg", title + ": ATE per extractor, ours and the paper's");
        }
        table.runtime_chart().save(out / (stem + "_runtime.svg"));
        html.image(stem + "_runtime.svg", title + ": extraction runtime per scan");
        if (ft.odometry) {
          // error against segment length, segments pooled over the sequences
          eval::line_plot lp;
          lp.title(title + ": translational error against segment length")
              .x_label("segment length [m]")
              .y_label("t_err [%]");
          bool any = false;
          for (std::size_t e = 0; e < names.size(); ++e) {
            std::vector<eval::kitti_result> per;
            for (const auto& f : ft.figures[e]) per.push_back(f.kitti);
            const auto bins = eval::errors_by_length(eval::pool(per));
            std::vector<double> x, y;
            for (const auto& b : bins) {
              x.push_back(b.key);
              y.push_back(100.0 * b.translation_error);
            }
            if (!x.empty()) {
              eval::plot_series ps;
              ps.label = names[e];
              ps.x = x;
              ps.y = y;
              ps.markers = true;
              lp.add(std::move(ps));
              any = true;
            }
          }
          if (any) {
            lp.save(out / (stem + "_error_vs_length.svg"));
            html.image(stem + "_error_vs_length.svg", title + ": t_err against segment length");
          }
          for (std::size_t q = 0; q < ft.sequences.size(); ++q) {
            std::vector<std::pair<std::string, radar_extract::trajectory>> paths;
            for (std::size_t e = 0; e < names.size(); ++e) {
              paths.emplace_back(names[e], ft.figures[e][q].estimate);
              radar_extract::io::write_tum_poses(
                  out / ((variant == "tuned" ? "tuned_" : "") + ft.sequences[q]->name() + "_" +
                         names[e] + ".tum"),
                  ft.figures[e][q].estimate);
            }
            if (ft.figures.empty() || ft.figures[0][q].truth.size() < 2) continue;
            const std::string file =
                (variant == "tuned" ? "tuned_" : "") + ft.sequences[q]->name() + "_paths.svg";
            eval::trajectory_plot(ft.figures[0][q].truth, paths,
                                  ft.sequences[q]->name() + ": estimates over the ground truth")
                .save(out / file);
            html.image(file, ft.sequences[q]->name() + ": estimated paths over the ground truth");
          }
        }
        if (variant == "paper" && !ft.sequences.empty()) {
          const auto& first = *ft.sequences.front();
          const std::size_t k = std::min(figure_scan, first.size() - 1);
          std::vector<std::string> presets;
          std::vector<ex::parameter_map> pm;
          for (const auto& n : names) {
            presets.push_back(opt.preset == "auto" ? first.auto_preset() : opt.preset);
            pm.push_back(opt.params.count(n) ? opt.params.at(n) : ex::parameter_map{});
          }
          study::save_figure_one(out / (stem + "_figure1.png"), first.frame_at(k), names, presets,
                                 pm);
          std::string order;
          for (const auto& n : names) order += (order.empty() ? "" : ", ") + n;
          html.image(stem + "_figure1.png",
                     title + ": Figure 1, each extractor's points (red) over scan " +
                         std::to_string(k) + " of " + first.name() +
                         "; panels left to right, top to bottom: " + order);
        }
      }
    }
    if (tune) {
      std::string tmd =
          "| Firmware | Extractor | Paper parameters | Tuned parameters | Mean training ATE (%) | "
          "Grid points | Test ATE (%), paper | Test ATE (%), tuned |\n"
          "|---|---|---|---|---|---|---|---|\n";
      const auto ate_of = [&](const std::string& v, const tuning_row& t) {
        const auto it = test_ate.find({v, t.firmware, t.extractor});
        return it == test_ate.end() ? std::string("-") : study::cell(it->second, "%.2f");
      };
      for (const auto& t : tuning_rows) {
        const auto p = eval::paper_result_of(t.firmware, t.extractor);
        tmd += "| " + t.firmware + " | " + t.extractor + " | " +
               (p ? std::string(p->parameters) : std::string("-")) + " | " + t.parameters + " | " +
               study::cell(t.training_ate, "%.3f") + " | " + std::to_string(t.points) + " | " +
               ate_of("paper", t) + " | " + ate_of("tuned", t) + " |\n";
      }
      md += "## Tuning (coarse then fine grid, scored by mean ATE on the training sequences)\n\n" +
            tmd;
      html.heading("Tuning").markdown_table(tmd);
      fmt::print("\n## Tuning\n\n{}", tmd);
    }
    eval::detail::write_text_file(out / "report.md", md);
    eval::detail::write_text_file(out / "report.csv", csv);
    eval::detail::write_text_file(out / "report.json", report.dump(2) + "\n");
    html.save(out / "report.html");
    fmt::print(
        "\nstudy: {} unit(s) in {:.1f} s; wrote {}/report.md, report.csv, report.json, "
        "report.html\n",
        plans.size(), seconds, out_dir);
    return 0;
  });
}
