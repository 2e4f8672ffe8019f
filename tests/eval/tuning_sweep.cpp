// SPDX-License-Identifier: BSD-3-Clause
#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include <radar_extract/eval/tuning_sweep.hpp>

namespace eval = radar_extract::eval;

TEST_CASE("tuning_sweep: visits the whole grid and finds the minimum of a bowl") {
  const std::vector<eval::parameter_axis> axes{{"T", eval::linspace(10, 50, 5)},
                                               {"k", {1, 2, 3, 4, 5, 6}}};
  std::size_t calls = 0, progress_calls = 0;
  const auto r = eval::grid_sweep(
      axes,
      [&](const eval::parameter_point& p) {
        ++calls;
        return std::pow(p.at("T") - 30.0, 2) + std::pow(p.at("k") - 4.0, 2);
      },
      eval::sweep_goal::minimize,
      [&](std::size_t i, std::size_t n, const eval::parameter_point&, double) {
        ++progress_calls;
        CHECK(i <= n);
        CHECK(n == 30);
      });
  CHECK(calls == 30);
  CHECK(progress_calls == 30);
  REQUIRE(r.points.size() == 30);
  CHECK(r.points[0].values == std::vector<double>{10, 1});
  CHECK(r.points[1].values == std::vector<double>{10, 2});  // last axis fastest
  CHECK(r.best_point().at("T") == 30.0);
  CHECK(r.best_point().at("k") == 4.0);
  CHECK(r.best_score() == 0.0);
  CHECK(r.best_point().to_string() == "T=30,k=4");
  const std::string csv = r.to_csv("t_err");
  CHECK(csv.rfind("T,k,t_err\n", 0) == 0);
  CHECK(r.to_markdown().find("| **30** | **4** | **0** |") != std::string::npos);
  CHECK_THROWS_AS((void)r.best_point().at("z"), radar_extract::input_error);
}

TEST_CASE("tuning_sweep: failures are recorded, never picked; maximize works") {
  const std::vector<eval::parameter_axis> axes{{"x", {1, 2, 3, 4}}};
  const auto r = eval::grid_sweep(
      axes,
      [](const eval::parameter_point& p) {
        const double x = p.at("x");
        if (x == 4) throw std::runtime_error("diverged");
        if (x == 3) return std::numeric_limits<double>::quiet_NaN();
        return x;
      },
      eval::sweep_goal::maximize);
  CHECK(r.best_point().at("x") == 2.0);
  CHECK(std::isnan(r.scores[2]));
  CHECK(std::isnan(r.scores[3]));
  CHECK(r.to_csv().find("failed") != std::string::npos);
  const auto none = eval::grid_sweep(
      axes, [](const eval::parameter_point&) { return std::numeric_limits<double>::infinity(); });
  CHECK(!none.has_best);
  CHECK_THROWS_AS((void)none.best_point(), radar_extract::input_error);
  const std::vector<eval::parameter_axis> empty_axis{{"y", {}}};
  CHECK_THROWS_AS(
      (void)eval::grid_sweep(empty_axis, [](const eval::parameter_point&) { return 0.0; }),
      radar_extract::input_error);
  CHECK(eval::linspace(0, 1, 3) == std::vector<double>{0.0, 0.5, 1.0});
}
