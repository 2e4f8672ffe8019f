// SPDX-License-Identifier: BSD-3-Clause
// compare_extractors: the Slurm options (--slurm, --merge, --status and the job sizes) and the
// command line an array task, a merge or a status query runs with: the study's own arguments
// saved by --slurm in DIR/slurm/study.args, so every later step repeats the same study.
#pragma once

#include <algorithm>
#include <cstddef>
#include <exception>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <CLI/CLI.hpp>

#include <radar_extract/error.hpp>
#include <radar_extract/eval/argument_file.hpp>
#include <radar_extract/parse_value.hpp>

#include "program.hpp"

namespace study {

/// What this run of compare_extractors does.
enum class run_mode {
  local,    ///< run the study here and write the report
  prepare,  ///< --slurm DIR: write the next stage's units and sbatch array script
  task,     ///< --slurm-task DIR (inside the generated script): run one array task's units
  merge,    ///< --merge DIR: the report from the stored units (refused while any is missing)
  status    ///< --status DIR: done / failed / missing units
};

struct slurm_options {
  run_mode mode = run_mode::local;
  std::string dir;  ///< the study folder (report, DIR/units, DIR/slurm)
  std::string partition;
  std::size_t time_minutes = 0;        ///< per task; 0 = from the measured per-unit cost
  std::size_t memory_mb = 0;           ///< per task; 0 = from the measured per-unit cost
  std::size_t cpus_per_task = 1;       ///< worker threads of each task
  std::size_t units_per_task = 0;      ///< 0 = about 30 minutes of measured work per task
  std::size_t stage = 0;               ///< --slurm-task: the stage the task belongs to
  std::vector<std::string> arguments;  ///< the study's own arguments (saved by --slurm)

  /// The folder of the Slurm files.
  [[nodiscard]] std::filesystem::path slurm_dir() const {
    return std::filesystem::path(dir) / "slurm";
  }
};

/// Options whose value is not part of the study itself (not saved, not repeated).
inline constexpr std::string_view slurm_only_options[] = {
    "--slurm", "--merge", "--status",        "--slurm-task",     "--slurm-stage", "--partition",
    "--time",  "--mem",   "--cpus-per-task", "--units-per-task", "--out",         "--threads"};

/// @brief The study's own arguments of `argv` (without program name, Slurm options, --out and
/// --threads, in both `--name value` and `--name=value` forms).
[[nodiscard]] inline std::vector<std::string> study_arguments(int argc, char** argv) {
  std::vector<std::string> out;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const std::string name = a.substr(0, a.find('='));
    if (std::find(std::begin(slurm_only_options), std::end(slurm_only_options), name) ==
        std::end(slurm_only_options)) {
      out.push_back(a);
      continue;
    }
    if (name == a) ++i;  // "--name value": skip the value too
  }
  return out;
}

/// @brief The command line to parse: `argv` itself, or, for `--merge DIR`, `--status DIR` and
/// `--slurm-task DIR` given first, the study's arguments saved in DIR/slurm/study.args followed
/// by `argv`'s own. Owns the strings `argv()` points into.
class command_line {
 public:
  command_line(int argc, char** argv) {
    words_.emplace_back(argc > 0 ? argv[0] : "compare_extractors");
    if (argc >= 3) {
      const std::string first = argv[1];
      if (first == "--merge" || first == "--status" || first == "--slurm-task") {
        try {
          const auto saved = radar_extract::eval::argument_file::load(
              std::filesystem::path(argv[2]) / "slurm" / "study.args");
          for (const auto& a : saved)
            if (std::find(std::begin(slurm_only_options), std::end(slurm_only_options),
                          a.substr(0, a.find('='))) != std::end(slurm_only_options))
              throw radar_extract::input_error(std::string(argv[2]) + "/slurm/study.args",
                                               "holds the Slurm option " + a);
          words_.insert(words_.end(), saved.begin(), saved.end());
        } catch (const radar_extract::input_error&) {
          load_error_ = std::current_exception();  // reported once the program runs
        }
      }
    }
    for (int i = 1; i < argc; ++i) words_.emplace_back(argv[i]);
    for (auto& w : words_) pointers_.push_back(w.data());
    pointers_.push_back(nullptr);
  }
  command_line(const command_line&) = delete;
  command_line& operator=(const command_line&) = delete;
  [[nodiscard]] int argc() const noexcept { return static_cast<int>(words_.size()); }
  [[nodiscard]] char** argv() noexcept { return pointers_.data(); }
  /// Throws the error of reading DIR/slurm/study.args, if there was one.
  void rethrow_load_error() const {
    if (load_error_) std::rethrow_exception(load_error_);
  }

 private:
  std::vector<std::string> words_;
  std::vector<char*> pointers_;
  std::exception_ptr load_error_;
};

/// The job sizes a user may ask for: beyond these bounds a value is a typo, not a request.
inline constexpr radar_extract::count_range slurm_stage{
    .max = 1000, .max_reason = "a sanity bound: a study has a few stages"};
inline constexpr radar_extract::count_range slurm_minutes{
    .max = 525600, .max_reason = "a sanity bound: one year per task"};
inline constexpr radar_extract::count_range slurm_memory_mb{
    .max = 16777216, .max_reason = "a sanity bound: 16 TB per task"};
/// Each array task is run with `--threads` set to it, so it stops where that option does.
inline constexpr radar_extract::count_range slurm_cpus{
    .min = 1,
    .max = program::thread_count.max,
    .max_reason = "each array task runs with --threads set to it (at most 1024)"};
inline constexpr radar_extract::count_range slurm_units{
    .max = 100000000, .max_reason = "a sanity bound, far beyond any study's unit count"};

/// Adds the Slurm options to `app`; `finish` (after parsing) sets the mode and checks them.
inline void add_slurm_options(CLI::App& app, slurm_options& s, std::string& merge_dir,
                              std::string& status_dir, std::string& task_dir) {
  app.add_option("--slurm", s.dir,
                 "write the study's units and an sbatch array script into DIR (the study "
                 "folder) and print the sbatch command; run it again after each stage (tuning)");
  app.add_option("--merge", merge_dir, "write the report of the study prepared in DIR");
  app.add_option("--status", status_dir,
                 "how many units of the study in DIR are done, failed (with the task's log) "
                 "and missing");
  app.add_option("--slurm-task", task_dir,
                 "run one array task of DIR (used by the generated script; index from "
                 "SLURM_ARRAY_TASK_ID)");
  // Counts read strictly (program.hpp): `-1` is refused, never wrapped to a huge request.
  program::add_count(app, "--slurm-stage", s.stage, slurm_stage, "the stage of --slurm-task");
  app.add_option("--partition", s.partition, "--slurm: Slurm partition (default: the cluster's)");
  program::add_count(app, "--time", s.time_minutes, slurm_minutes,
                     "--slurm: minutes per task (default 0: twice the measured estimate + 5)");
  program::add_count(app, "--mem", s.memory_mb, slurm_memory_mb,
                     "--slurm: MB of memory per task (default 0: measured process + scans + 25 %)");
  program::add_count(app, "--cpus-per-task", s.cpus_per_task, slurm_cpus,
                     "--slurm: CPUs (worker threads) per task");
  program::add_count(app, "--units-per-task", s.units_per_task, slurm_units,
                     "--slurm: units per array task (default 0: about 30 min of measured work)");
}

/// Sets `s.mode` and `s.dir` from the parsed options; at most one mode.
inline void finish_slurm_options(slurm_options& s, const std::string& merge_dir,
                                 const std::string& status_dir, const std::string& task_dir,
                                 int argc, char** argv) {
  const int modes = !s.dir.empty() + !merge_dir.empty() + !status_dir.empty() + !task_dir.empty();
  if (modes > 1)
    throw radar_extract::input_error("--slurm, --merge, --status, --slurm-task",
                                     "give at most one of them");
  if (!s.dir.empty()) {
    s.mode = run_mode::prepare;
    s.arguments = study_arguments(argc, argv);
  } else if (!merge_dir.empty()) {
    s.mode = run_mode::merge;
    s.dir = merge_dir;
  } else if (!status_dir.empty()) {
    s.mode = run_mode::status;
    s.dir = status_dir;
  } else if (!task_dir.empty()) {
    s.mode = run_mode::task;
    s.dir = task_dir;
    if (s.stage == 0) throw radar_extract::input_error("--slurm-task", "needs --slurm-stage N");
  }
  if (s.mode == run_mode::local) return;
  for (int i = 1; i < argc; ++i)
    if (std::string_view(argv[i]) == "--out" || std::string_view(argv[i]).rfind("--out=", 0) == 0)
      throw radar_extract::input_error("--out",
                                       "the study folder is the --slurm/--merge/--status "
                                       "folder itself; drop --out");
  s.dir = std::filesystem::absolute(s.dir).lexically_normal();
}

}  // namespace study
