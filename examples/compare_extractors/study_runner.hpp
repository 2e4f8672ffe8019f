// SPDX-License-Identifier: BSD-3-Clause
// compare_extractors: where a study's units run. Locally (every core, run_study), or on a
// Slurm cluster: --slurm DIR writes the first stage whose units are not all stored as an
// sbatch array (DIR/slurm/stage<k>.{units,sbatch}), each array task runs its slice of that
// list (--slurm-task), --status DIR says what is done, failed or missing, and --merge DIR
// writes the report once every unit is stored. A stage is one run_study call of the study:
// without --tune only the testing units (stage 1); with --tune the coarse grid (1), the fine
// grid (2, needs 1's scores) and the testing units (3, need the tuned parameters).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <fmt/core.h>
#include <sys/resource.h>
#include <time.h>
#include <unistd.h>

#include <radar_extract/error.hpp>
#include <radar_extract/eval/argument_file.hpp>
#include <radar_extract/eval/detail/svg.hpp>
#include <radar_extract/eval/progress_bar.hpp>
#include <radar_extract/eval/result_store.hpp>
#include <radar_extract/eval/slurm_array_script.hpp>
#include <radar_extract/eval/slurm_job_size.hpp>
#include <radar_extract/eval/task_attempt.hpp>
#include <radar_extract/eval/unit_result.hpp>

#include "slurm_options.hpp"
#include "study_run.hpp"

namespace study {

namespace fs = std::filesystem;

class study_runner {
 public:
  study_runner(slurm_options options, const eval::result_store& store, std::size_t threads,
               bool quiet)
      : opt_(std::move(options)), store_(store), threads_(threads), quiet_(quiet) {}

  /// The results of stage `stage`'s `plans` (in plan order) as far as this mode has them;
  /// afterwards `proceed()` says whether the study can go on to its next stage or report.
  [[nodiscard]] std::vector<eval::unit_result> run(std::size_t stage,
                                                   const std::vector<unit_plan>& plans,
                                                   const std::string& label) {
    if (opt_.mode == run_mode::local) return run_study(plans, store_, threads_, quiet_, label);
    std::vector<eval::unit_result> results(plans.size());
    std::vector<bool> stored(plans.size(), false);
    std::size_t missing = 0, stale = 0;
    corrupt_.clear();
    for (std::size_t i = 0; i < plans.size(); ++i) {
      try {
        eval::result_store::entry e = store_.lookup(plans[i].unit);
        if (e.status == eval::result_store::entry::state::current) {
          results[i] = std::move(*e.result);
          stored[i] = true;
          continue;
        }
        if (e.status == eval::result_store::entry::state::stale && stale++ == 0)
          fmt::print(stderr,
                     "{}: stored units computed by other code count as not stored (e.g. {})\n",
                     label, e.why);
      } catch (const radar_extract::input_error& e) {  // unreadable: redone by its task
        corrupt_[plans[i].unit.file_name()] = e.what();
      }
      ++missing;
    }
    switch (opt_.mode) {
      case run_mode::prepare:
        if (missing > 0) {
          prepare(stage, plans, label, stored);
          proceed_ = false;
        }
        break;
      case run_mode::status:
        report_status(stage, plans, label, stored);
        proceed_ = missing == 0;
        break;
      case run_mode::merge:
        if (missing > 0) {
          report_status(stage, plans, label, stored);
          fmt::print(stderr, "--merge {}: {} unit(s) of stage {} ({}) are not stored\n", opt_.dir,
                     missing, stage, label);
          exit_code_ = 1;
          proceed_ = false;
          return results;
        }
        return run_study(plans, store_, threads_, quiet_, label);  // prints "N stored, 0 to run"
      case run_mode::task:
        if (stage < opt_.stage && missing > 0)
          throw radar_extract::input_error("--slurm-task stage " + std::to_string(opt_.stage),
                                           "stage " + std::to_string(stage) + " (" + label +
                                               ") has " + std::to_string(missing) +
                                               " unit(s) not stored; see --status " + opt_.dir);
        if (stage == opt_.stage) {
          run_task(stage, plans, label);
          proceed_ = false;
        }
        break;
      case run_mode::local:
        break;
    }
    return results;
  }

  /// Whether the study goes on after the last `run` (its next stage, then the report).
  [[nodiscard]] bool proceed() const noexcept { return proceed_; }
  /// Whether this mode writes the report once every stage has run.
  [[nodiscard]] bool writes_report() const noexcept {
    return opt_.mode == run_mode::local || opt_.mode == run_mode::merge;
  }

  /// Ends a run that does not write the report; returns the exit code.
  [[nodiscard]] int finish() const {
    if (opt_.mode == run_mode::prepare && proceed_)
      fmt::print("slurm: every unit of the study is stored; write the report with\n  {}\n",
                 merge_command());
    if (opt_.mode == run_mode::status) {
      if (proceed_) {
        fmt::print("status: every unit of every stage is done; write the report with\n  {}\n",
                   merge_command());
        return 0;
      }
      return 2;
    }
    return exit_code_;
  }

 private:
  [[nodiscard]] fs::path stage_file(std::size_t stage, const std::string& ext) const {
    return opt_.slurm_dir() / ("stage" + std::to_string(stage) + ext);
  }
  [[nodiscard]] fs::path attempt_file(std::size_t stage, std::size_t task) const {
    return opt_.slurm_dir() / "attempts" /
           ("stage" + std::to_string(stage) + "_task" + std::to_string(task));
  }
  [[nodiscard]] std::string merge_command() const {
    return executable() + " --merge " + eval::shell_quote(opt_.dir);
  }
  [[nodiscard]] static std::string executable() {
    std::error_code ec;
    const auto exe = fs::read_symlink("/proc/self/exe", ec);
    return ec ? std::string("compare_extractors") : exe.string();
  }

  /// Plan indices in slice order: by sequence (stable), so a task's units share their scans.
  [[nodiscard]] static std::vector<std::size_t> slice_order(const std::vector<unit_plan>& plans) {
    std::vector<std::size_t> order(plans.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return plans[a].unit.sequence < plans[b].unit.sequence;
    });
    return order;
  }

  /// A stage's unit list: unit file name -> array task, as --slurm wrote it.
  [[nodiscard]] std::map<std::string, std::size_t> read_unit_list(std::size_t stage) const {
    std::map<std::string, std::size_t> tasks;
    const fs::path file = stage_file(stage, ".units");
    std::ifstream in(file);
    std::string line;
    std::size_t line_no = 0;
    while (std::getline(in, line)) {
      ++line_no;
      if (line.empty() || line[0] == '#') continue;
      std::istringstream f(line);
      std::size_t task = 0;
      std::string name;
      if (!(f >> task >> name))
        throw radar_extract::input_error(file.string() + ":" + std::to_string(line_no),
                                         "expected 'TASK UNIT_FILE ...'");
      tasks[name] = task;
    }
    return tasks;
  }

  /// CPU seconds of this process (the measurement is single-threaded; a busy machine's wall
  /// time would overstate the cost).
  [[nodiscard]] static double cpu_seconds() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
  }

  /// Runs a few scans of one unit per extractor to measure what a unit costs here.
  [[nodiscard]] eval::unit_cost measure(const std::vector<unit_plan>& plans,
                                        const std::vector<bool>& stored) const {
    eval::unit_cost cost;
    std::set<std::string> seen;
    std::map<const sequence_source*, std::vector<frame>> frames;
    eval::progress_bar silent(0, "measure", stderr, false);
    for (std::size_t i = 0; i < plans.size(); ++i) {
      if (stored[i] || !seen.insert(plans[i].unit.extractor).second) continue;
      cost.scans_per_unit = std::max(cost.scans_per_unit, plans[i].frames);
      unit_plan sample = plans[i];
      sample.frames = std::min<std::size_t>(plans[i].frames, 10);
      if (sample.frames == 0) continue;
      auto& f = frames[sample.source];
      if (f.empty()) {
        const double t0 = cpu_seconds();
        f = sample.source->frames(sample.frames);
        const double s = cpu_seconds() - t0;
        cost.render_seconds_per_scan =
            std::max(cost.render_seconds_per_scan, s / static_cast<double>(f.size()));
        const auto v = f.front().scan.view();
        cost.bytes_per_scan = std::max(
            cost.bytes_per_scan, static_cast<double>(v.samples.size() + v.azimuth_count * 19));
      }
      const double t0 = cpu_seconds();
      (void)run_unit(sample, f, silent);
      const double s = cpu_seconds() - t0;
      cost.seconds_per_scan = std::max(cost.seconds_per_scan,
                                       s / static_cast<double>(std::min(sample.frames, f.size())));
    }
    rusage usage{};
    if (getrusage(RUSAGE_SELF, &usage) == 0)
      cost.process_bytes = static_cast<double>(usage.ru_maxrss) * 1024.0;  // Linux: kB
    return cost;
  }

  /// --slurm: writes stage `stage`'s unit list and sbatch script (tasks with a missing unit).
  void prepare(std::size_t stage, const std::vector<unit_plan>& plans, const std::string& label,
               const std::vector<bool>& stored) const {
    fs::create_directories(opt_.slurm_dir() / "logs");
    fs::create_directories(opt_.slurm_dir() / "attempts");
    const std::string prefix = "stage" + std::to_string(stage) + "_";  // an earlier preparation's
    for (const auto& e : fs::directory_iterator(opt_.slurm_dir() / "attempts"))
      if (e.path().filename().string().rfind(prefix, 0) == 0) fs::remove(e.path());
    eval::argument_file::save(opt_.slurm_dir() / "study.args", opt_.arguments);
    const eval::unit_cost cost = measure(plans, stored);
    const auto size =
        eval::slurm_job_size::estimate(cost, plans.size(), opt_.cpus_per_task, opt_.units_per_task,
                                       opt_.time_minutes, opt_.memory_mb);
    const auto order = slice_order(plans);
    std::string list = "# stage " + std::to_string(stage) + " (" + label +
                       "): " + std::to_string(plans.size()) + " unit(s), " +
                       std::to_string(size.units_per_task) + " per task, " +
                       std::to_string(size.tasks) +
                       " task(s)\n# task unit_file extractor "
                       "sequence parameters\n";
    std::set<std::size_t> todo;
    std::size_t missing = 0;
    for (std::size_t k = 0; k < order.size(); ++k) {
      const auto& u = plans[order[k]].unit;
      const std::size_t task = k / size.units_per_task;
      list += std::to_string(task) + " " + u.file_name() + " " + u.extractor + " " + u.sequence +
              " " + (u.parameters.empty() ? "-" : u.parameters) + "\n";
      if (!stored[order[k]]) {
        todo.insert(task);
        ++missing;
      }
    }
    eval::detail::write_text_file(stage_file(stage, ".units"), list);

    eval::slurm_array_script script;
    script.job_name = "compare_extractors-stage" + std::to_string(stage);
    script.tasks.assign(todo.begin(), todo.end());
    script.partition = opt_.partition;
    script.time_minutes = size.time_minutes;
    script.memory_mb = size.memory_mb;
    script.cpus_per_task = size.cpus_per_task;
    script.output =
        (opt_.slurm_dir() / "logs").string() + "/stage" + std::to_string(stage) + "_%A_%a.log";
    script.chdir = fs::current_path().string();
    script.comment = "compare_extractors --slurm: stage " + std::to_string(stage) + " (" + label +
                     ") of the study in " + opt_.dir + "; " + std::to_string(missing) +
                     " unit(s) to run in " + std::to_string(todo.size()) + " task(s)";
    script.command = {eval::shell_quote(executable()),
                      "--slurm-task",
                      eval::shell_quote(opt_.dir),
                      "--slurm-stage",
                      std::to_string(stage),
                      "--threads",
                      std::to_string(size.cpus_per_task)};
    const fs::path sbatch = stage_file(stage, ".sbatch");
    eval::detail::write_text_file(sbatch, script.text());
    fmt::print(
        "slurm: stage {} ({}): {} unit(s), {} stored, {} to run in {} array task(s) of {} "
        "unit(s)\nslurm: measured {:.1f} ms CPU per scan (slowest extractor) + {:.1f} ms per scan "
        "produced, {} scans per unit: about {:.1f} s per unit; process {:.0f} MB, scans {:.1f} MB "
        "per sequence\nslurm: per task {} CPU(s), --time={} --mem={}M{}\nslurm: wrote {} and {}\n"
        "submit with:\n  sbatch {}\n",
        stage, label, plans.size(), plans.size() - missing, missing, todo.size(),
        size.units_per_task, 1e3 * cost.seconds_per_scan, 1e3 * cost.render_seconds_per_scan,
        cost.scans_per_unit, cost.unit_seconds(), cost.process_bytes / 1048576.0,
        cost.bytes_per_scan * static_cast<double>(cost.scans_per_unit) / 1048576.0,
        size.cpus_per_task, eval::slurm_time(size.time_minutes), size.memory_mb,
        opt_.partition.empty() ? "" : " --partition=" + opt_.partition, sbatch.string(),
        stage_file(stage, ".units").string(), eval::shell_quote(sbatch.string()));
    if (label.rfind("tune", 0) == 0)
      fmt::print(
          "after it has finished, run this same command again for the next stage (the tuning's "
          "fine grid depends on the coarse scores, the testing units on the tuned "
          "parameters)\n");
  }

  /// --slurm-task: runs the units the unit list gives this array task.
  void run_task(std::size_t stage, const std::vector<unit_plan>& plans, const std::string& label) {
    const char* index = std::getenv("SLURM_ARRAY_TASK_ID");
    if (index == nullptr || *index == '\0')
      throw radar_extract::input_error("--slurm-task", "SLURM_ARRAY_TASK_ID is not set");
    const std::size_t task = std::stoul(index);
    const auto list = read_unit_list(stage);
    if (list.empty())
      throw radar_extract::input_error(stage_file(stage, ".units").string(),
                                       "no unit list (prepare the stage with --slurm)");
    std::vector<unit_plan> mine;
    std::size_t listed = 0;
    for (const auto& p : plans) {
      const auto it = list.find(p.unit.file_name());
      if (it == list.end()) continue;
      ++listed;
      if (it->second == task) mine.push_back(p);
    }
    if (listed != list.size())
      throw radar_extract::input_error(
          stage_file(stage, ".units").string(),
          "lists units this study does not have (the study changed since --slurm prepared it)");
    // scans shared within the task: by sequence, as the list was cut
    std::stable_sort(mine.begin(), mine.end(), [](const unit_plan& a, const unit_plan& b) {
      return a.unit.sequence < b.unit.sequence;
    });
    for (const auto& p : mine)
      if (corrupt_.count(p.unit.file_name())) {
        fmt::print(stderr, "slurm task {}: redoing the unreadable result {}\n", task,
                   corrupt_.at(p.unit.file_name()));
        fs::remove(store_.path_of(p.unit));
      }
    eval::task_attempt attempt;
    attempt.state = "started";
    const char* array_job = std::getenv("SLURM_ARRAY_JOB_ID");
    if (array_job != nullptr && *array_job != '\0')
      attempt.job = std::string(array_job) + "_" + std::to_string(task);
    attempt.log = (opt_.slurm_dir() / "logs").string() + "/stage" + std::to_string(stage) + "_" +
                  (array_job ? array_job : "local") + "_" + std::to_string(task) + ".log";
    char host[256] = {};
    if (gethostname(host, sizeof host - 1) == 0) attempt.host = host;
    const fs::path marker = attempt_file(stage, task);
    fs::create_directories(marker.parent_path());
    attempt.save(marker);
    const auto results =
        run_study(mine, store_, threads_, quiet_, label + " task " + std::to_string(task));
    for (const auto& r : results)
      if (r.key.empty()) ++attempt.failed_units;
    attempt.state = "finished";
    attempt.save(marker);
    fmt::print("slurm task {} of stage {} ({}): {} unit(s), {} failed\n", task, stage, label,
               mine.size(), attempt.failed_units);
    exit_code_ = attempt.failed_units ? 1 : 0;
  }

  /// Whether Slurm still has the job `job` ("<array job>_<index>") queued or running.
  [[nodiscard]] static bool still_queued(const std::string& job) {
    if (job.empty() || job.find_first_not_of("0123456789_") != std::string::npos) return false;
    const std::string cmd = "squeue -h -o %T -j " + job + " 2>/dev/null";
    std::FILE* p = ::popen(cmd.c_str(), "r");
    if (p == nullptr) return false;
    char buf[128];
    std::string out;
    while (std::fgets(buf, sizeof buf, p)) out += buf;
    (void)::pclose(p);
    return out.find("PENDING") != std::string::npos || out.find("RUNNING") != std::string::npos ||
           out.find("CONFIGURING") != std::string::npos ||
           out.find("COMPLETING") != std::string::npos;
  }

  /// --status (and a refused --merge): done / running / failed / missing per unit.
  void report_status(std::size_t stage, const std::vector<unit_plan>& plans,
                     const std::string& label, const std::vector<bool>& stored) const {
    const auto list = read_unit_list(stage);
    std::size_t done = 0, running = 0;
    std::vector<std::string> failed, missing;
    std::set<std::size_t> redo;
    std::map<std::size_t, std::optional<eval::task_attempt>> attempts;
    for (std::size_t i = 0; i < plans.size(); ++i) {
      const auto& u = plans[i].unit;
      if (stored[i]) {
        ++done;
        continue;
      }
      const std::string what = u.sequence + " " + u.extractor + " (" + u.file_name() + ")";
      const auto it = list.find(u.file_name());
      if (const auto c = corrupt_.find(u.file_name()); c != corrupt_.end()) {
        failed.push_back(what + ": unreadable result (" + c->second + ")" +
                         (it == list.end() ? "" : "; task " + std::to_string(it->second)) +
                         " redoes it");
        if (it != list.end()) redo.insert(it->second);
        continue;
      }
      if (it == list.end()) {
        missing.push_back(what + ": not prepared; run the --slurm command for this stage");
        continue;
      }
      const std::size_t task = it->second;
      if (!attempts.count(task))
        attempts[task] = eval::task_attempt::load(attempt_file(stage, task));
      const auto& a = attempts[task];
      if (!a) {
        missing.push_back(what + ": task " + std::to_string(task) + " has not run");
        redo.insert(task);
      } else if (a->state == "started" && still_queued(a->job)) {
        ++running;
      } else {
        failed.push_back(
            what + ": task " + std::to_string(task) +
            (a->job.empty() ? "" : " (job " + a->job + ")") +
            (a->state == "started" ? " ended without finishing (killed, out of time or memory)"
             : a->failed_units > 0
                 ? " finished with " + std::to_string(a->failed_units) + " failed unit(s)"
                 : " finished, but the result is gone (removed or corrupted?)") +
            "; log " + a->log);
        redo.insert(task);
      }
    }
    fmt::print("stage {} ({}): {} unit(s): {} done, {} running, {} failed, {} missing\n", stage,
               label, plans.size(), done, running, failed.size(), missing.size());
    for (const auto& f : failed) fmt::print("  failed: {}\n", f);
    for (const auto& m : missing) fmt::print("  missing: {}\n", m);
    if (!redo.empty() && fs::exists(stage_file(stage, ".sbatch")))
      fmt::print(
          "  resubmit (only these tasks run units; stored units are skipped):\n"
          "    sbatch --array={} {}\n",
          eval::slurm_array_list({redo.begin(), redo.end()}),
          eval::shell_quote(stage_file(stage, ".sbatch").string()));
  }

  slurm_options opt_;
  const eval::result_store& store_;
  std::size_t threads_;
  bool quiet_;
  bool proceed_ = true;
  int exit_code_ = 0;
  std::map<std::string, std::string> corrupt_;  ///< unit file -> why it is unreadable (last run)
};

}  // namespace study
