// SPDX-License-Identifier: BSD-3-Clause
// compare_extractors: runs a study's units on every core. Each sequence's scans are produced
// once, shared by all units of that sequence and freed after its last unit; every finished
// unit goes to the result store, so an interrupted study resumes where it stopped.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdio>
#include <exception>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <fmt/core.h>

#include <radar_extract/eval/progress_bar.hpp>
#include <radar_extract/eval/result_store.hpp>
#include <radar_extract/eval/study_unit.hpp>
#include <radar_extract/eval/unit_result.hpp>
#include <radar_extract/eval/work_queue.hpp>
#include <radar_extract/extractors/registry.hpp>
#include <radar_extract/odometry/pipeline.hpp>

#include "study_odometry.hpp"
#include "study_sources.hpp"

namespace study {

namespace eval = radar_extract::eval;
namespace ex = radar_extract::extractors;
namespace odo = radar_extract::odometry;

/// A unit and how to run it.
struct unit_plan {
  eval::study_unit unit;
  std::string preset;             ///< preset given to the registry
  ex::parameter_map parameters;   ///< applied after the preset
  const sequence_source* source;  ///< the sequence
  std::size_t frames = 0;         ///< scans to run
  bool extraction_only = false;   ///< no odometry (runtime and points only)
  odometry_settings icp;          ///< --param icp.* (in the unit key's dataset version)
};

/// One extractor over one sequence's scans, through the odometry (or extraction only).
[[nodiscard]] inline eval::unit_result run_unit(const unit_plan& plan,
                                                const std::vector<frame>& frames,
                                                eval::progress_bar& bar) {
  eval::unit_result r;
  r.key = plan.unit.key();
  ex::any_extractor x =
      ex::registry::builtin().make(plan.unit.extractor, plan.preset, plan.parameters);
  std::unique_ptr<odo::pipeline<ex::any_extractor>> odometry;
  if (!plan.extraction_only)
    odometry = std::make_unique<odo::pipeline<ex::any_extractor>>(x, plan.icp);
  radar_extract::point_cloud cloud;
  std::size_t pending = 0;
  for (std::size_t k = 0; k < plan.frames && k < frames.size(); ++k) {
    const frame& f = frames[k];
    eval::scan_record s;
    s.timestamp_us = f.scan.timestamp_us();
    s.truth = f.truth;
    if (plan.extraction_only) {
      cloud.clear();
      cloud.scan_timestamp_us = s.timestamp_us;
      const auto t0 = std::chrono::steady_clock::now();
      x.extract(f.scan.view(), cloud);
      s.extract_ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      s.points = cloud.size();
    } else {
      const odo::scan_result res = odometry->process(f.scan.view());
      s.extract_ms = res.times.extract_ms;
      s.points = odometry->last_cloud().size();
      s.flagged = odo::is_flagged(res.status);
      s.timestamp_us = res.timestamp_us;
      s.estimate = res.pose;
    }
    r.scans.push_back(s);
    if (++pending == 10) {
      bar.advance(pending);
      pending = 0;
    }
  }
  bar.advance(pending, 1);
  return r;
}

/// @brief Runs every plan whose result is not in `store` on `threads` threads (0 = all
/// cores), in plan order (plans of one sequence adjacent), and returns every plan's result,
/// stored or new, in plan order. Failed units are reported and left out of the store (a
/// re-run retries them); their result is empty.
[[nodiscard]] inline std::vector<eval::unit_result> run_study(const std::vector<unit_plan>& plans,
                                                              const eval::result_store& store,
                                                              std::size_t threads, bool quiet,
                                                              const std::string& label) {
  std::vector<eval::unit_result> results(plans.size());
  std::vector<std::size_t> todo;
  std::size_t scans = 0;
  std::size_t stale = 0;
  std::string stale_example;
  for (std::size_t i = 0; i < plans.size(); ++i) {
    eval::result_store::entry stored = store.lookup(plans[i].unit);
    if (stored.status == eval::result_store::entry::state::current) {
      results[i] = std::move(*stored.result);
    } else {
      if (stored.status == eval::result_store::entry::state::stale && stale++ == 0)
        stale_example = stored.why;
      todo.push_back(i);
      scans += plans[i].frames;
    }
  }
  if (stale > 0)
    fmt::print(stderr, "{}: {} stored unit(s) computed by other code are run again (e.g. {})\n",
               label, stale, stale_example);
  fmt::print(stderr, "{}: {} unit(s), {} stored, {} to run on {} thread(s)\n", label, plans.size(),
             plans.size() - todo.size(), todo.size(), eval::resolve_thread_count(threads));
  if (todo.empty()) return results;

  // Scans shared per sequence: loaded by the first unit that needs them, dropped after the last.
  struct bank {
    std::mutex mutex;
    std::shared_ptr<const std::vector<frame>> frames;
    std::size_t frames_loaded = 0;
    std::size_t remaining = 0;
  };
  std::vector<const sequence_source*> sources;
  std::vector<std::unique_ptr<bank>> banks;
  std::vector<std::size_t> bank_of(plans.size());
  for (const std::size_t i : todo) {
    std::size_t b = 0;
    while (b < sources.size() && sources[b] != plans[i].source) ++b;
    if (b == sources.size()) {
      sources.push_back(plans[i].source);
      banks.push_back(std::make_unique<bank>());
    }
    bank_of[i] = b;
    ++banks[b]->remaining;
  }

  eval::progress_bar bar(scans, label, stderr, !quiet);
  bar.set_units(todo.size());
  std::mutex print;
  std::size_t failed = 0;
  eval::run_parallel(todo.size(), threads, [&](std::size_t t) {
    const std::size_t i = todo[t];
    const unit_plan& plan = plans[i];
    bank& b = *banks[bank_of[i]];
    try {
      std::shared_ptr<const std::vector<frame>> frames;
      {
        const std::lock_guard lock(b.mutex);
        if (!b.frames) {
          std::size_t want = 0;  // the most any unit of this sequence needs
          for (const std::size_t j : todo)
            if (plans[j].source == plan.source) want = std::max(want, plans[j].frames);
          b.frames = std::make_shared<const std::vector<frame>>(plan.source->frames(want));
        }
        frames = b.frames;
      }
      eval::unit_result r = run_unit(plan, *frames, bar);
      store.save(plan.unit, r);
      results[i] = std::move(r);
    } catch (const std::exception& e) {
      const std::lock_guard lock(print);
      ++failed;
      fmt::print(stderr, "\n{}: unit {} on {} failed: {}\n", label, plan.unit.extractor,
                 plan.unit.sequence, e.what());
    }
    const std::lock_guard lock(b.mutex);
    if (--b.remaining == 0) b.frames.reset();
  });
  bar.finish();
  if (failed) fmt::print(stderr, "{}: {} unit(s) failed; re-run to retry them\n", label, failed);
  return results;
}

}  // namespace study
