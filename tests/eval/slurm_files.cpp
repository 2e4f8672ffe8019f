// SPDX-License-Identifier: BSD-3-Clause
// The Slurm side of the study, without a cluster: array script text, job sizes from a
// measured cost, task attempt records and saved argument files.
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include <radar_extract/error.hpp>
#include <radar_extract/eval/argument_file.hpp>
#include <radar_extract/eval/slurm_array_script.hpp>
#include <radar_extract/eval/slurm_job_size.hpp>
#include <radar_extract/eval/task_attempt.hpp>

namespace eval = radar_extract::eval;
namespace fs = std::filesystem;

namespace {
fs::path scratch(const std::string& name) {
  const fs::path p = fs::path(RADAR_EXTRACT_TEST_OUTPUT_DIR) / ("slurm_files_" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}
}  // namespace

TEST_CASE("slurm_array_script: time format, array lists, quoting and the script's lines") {
  CHECK(eval::slurm_time(5) == "00:05:00");
  CHECK(eval::slurm_time(61) == "01:01:00");
  CHECK(eval::slurm_time(24 * 60 + 90) == "1-01:30:00");
  CHECK(eval::slurm_array_list({0, 1, 2, 3, 5, 7, 8, 9}) == "0-3,5,7-9");
  CHECK(eval::slurm_array_list({4}) == "4");
  CHECK(eval::slurm_array_list({}).empty());
  CHECK(eval::shell_quote("a b") == "'a b'");
  CHECK(eval::shell_quote("it's") == "'it'\\''s'");

  eval::slurm_array_script s;
  s.job_name = "study";
  s.tasks = {0, 1, 2, 6};
  s.time_minutes = 90;
  s.memory_mb = 700;
  s.cpus_per_task = 2;
  s.output = "/logs/s_%A_%a.log";
  s.chdir = "/work";
  s.comment = "test";
  s.command = {"'/bin/prog'", "--slurm-task", "'/d'"};
  const std::string text = s.text();
  CHECK(text.rfind("#!/bin/bash\n# test\n", 0) == 0);
  CHECK(text.find("#SBATCH --array=0-2,6\n") != std::string::npos);
  CHECK(text.find("#SBATCH --cpus-per-task=2\n") != std::string::npos);
  CHECK(text.find("#SBATCH --mem=700M\n") != std::string::npos);
  CHECK(text.find("#SBATCH --time=01:30:00\n") != std::string::npos);
  CHECK(text.find("#SBATCH --output=/logs/s_%A_%a.log\n") != std::string::npos);
  CHECK(text.find("--partition") == std::string::npos);  // the cluster's default
  CHECK(text.find("\nexec '/bin/prog' --slurm-task '/d'\n") != std::string::npos);
  s.partition = "short";
  CHECK(s.text().find("#SBATCH --partition=short\n") != std::string::npos);
  s.tasks.clear();
  CHECK_THROWS_AS((void)s.text(), radar_extract::input_error);
}

TEST_CASE("slurm_job_size: units per task, time and memory follow the measured cost") {
  eval::unit_cost c;
  c.seconds_per_scan = 0.03;
  c.render_seconds_per_scan = 0.02;
  c.scans_per_unit = 400;  // 20 s per unit
  c.process_bytes = 100.0 * 1024 * 1024;
  c.bytes_per_scan = 1024.0 * 1024;  // 400 MB per sequence
  CHECK(c.unit_seconds() == doctest::Approx(20.0));

  // 30 min per task on 1 CPU: 90 units per task; 800 units -> 9 tasks
  auto s = eval::slurm_job_size::estimate(c, 800, 1);
  CHECK(s.units_per_task == 90);
  CHECK(s.tasks == 9);
  CHECK(s.time_minutes == 65);  // 2 x 90 x 20 s = 60 min, + 5
  // 1.25 x (100 MB + 1 sequence x 400 MB) = 625 MB -> 640 (64 MB steps)
  CHECK(s.memory_mb == 640);

  // 4 CPUs: 4x the units per task in the same time; memory for 4 sequences
  s = eval::slurm_job_size::estimate(c, 800, 4);
  CHECK(s.units_per_task == 360);
  CHECK(s.tasks == 3);
  CHECK(s.time_minutes == 65);
  CHECK(s.memory_mb == 2176);  // 1.25 x (100 MB + 4 x 400 MB) = 2125 MB -> 2176
  // given values win
  s = eval::slurm_job_size::estimate(c, 10, 1, 3, 7, 999);
  CHECK(s.units_per_task == 3);
  CHECK(s.tasks == 4);
  CHECK(s.time_minutes == 7);
  CHECK(s.memory_mb == 999);
  // never more than max_array_size tasks; never more units per task than units
  c.scans_per_unit = 400000;
  s = eval::slurm_job_size::estimate(c, 5000, 1);
  CHECK(s.tasks <= 1000);
  CHECK(s.units_per_task == 5);
  s = eval::slurm_job_size::estimate(c, 2, 1, 10);
  CHECK(s.units_per_task == 2);
  CHECK(s.tasks == 1);
  CHECK_THROWS_AS((void)eval::slurm_job_size::estimate(c, 0, 1), radar_extract::input_error);
  CHECK_THROWS_AS((void)eval::slurm_job_size::estimate(c, 3, 0), radar_extract::input_error);
}

TEST_CASE("task_attempt: written, read back, rewritten; a file without a state is refused") {
  const fs::path dir = scratch("attempt");
  const fs::path file = dir / "stage1_task3";
  CHECK_FALSE(eval::task_attempt::load(file).has_value());
  eval::task_attempt a{"started", "12_3", "/logs/stage1_12_3.log", "node7", 0};
  a.save(file);
  auto b = eval::task_attempt::load(file);
  REQUIRE(b.has_value());
  CHECK(b->state == "started");
  CHECK(b->job == "12_3");
  CHECK(b->log == "/logs/stage1_12_3.log");
  CHECK(b->host == "node7");
  a.state = "finished";
  a.failed_units = 2;
  a.save(file);
  b = eval::task_attempt::load(file);
  REQUIRE(b.has_value());
  CHECK(b->state == "finished");
  CHECK(b->failed_units == 2);
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++files;
  CHECK(files == 1);  // no temporary left behind
  { std::ofstream(dir / "bad") << "job 1\n"; }
  CHECK_THROWS_AS((void)eval::task_attempt::load(dir / "bad"), radar_extract::input_error);
}

TEST_CASE("argument_file: arguments round-trip exactly; newlines and foreign files refused") {
  const fs::path dir = scratch("args");
  const std::vector<std::string> args{"--dataset", "boreas:/data/a b", "--param", "ca.threshold=35",
                                      "",          "--quiet"};
  eval::argument_file::save(dir / "study.args", args);
  CHECK(eval::argument_file::load(dir / "study.args") == args);
  CHECK_THROWS_AS(eval::argument_file::save(dir / "x", {"a\nb"}), radar_extract::input_error);
  { std::ofstream(dir / "foreign") << "--dataset\nsim-F2\n"; }
  CHECK_THROWS_AS((void)eval::argument_file::load(dir / "foreign"), radar_extract::input_error);
  CHECK_THROWS_AS((void)eval::argument_file::load(dir / "absent"), radar_extract::input_error);
}
