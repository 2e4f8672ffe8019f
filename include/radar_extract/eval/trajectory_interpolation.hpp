// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include <Eigen/Geometry>

#include <radar_extract/error.hpp>
#include <radar_extract/stamped_pose.hpp>

namespace radar_extract::eval {

/// @brief The poses of `reference` at `times_us`: exact where a time matches a pose, else
/// linear in translation and spherical-linear in rotation between the two neighbours (a
/// constant-velocity interpolation; pyboreas' `--no-solver` WNOA interpolation agrees at the
/// knots and differs between them by second-order terms). Times outside the reference span
/// throw `input_error` (no extrapolation).
[[nodiscard]] inline trajectory interpolate(const trajectory& reference,
                                            std::span<const std::int64_t> times_us) {
  if (reference.empty()) throw input_error("eval::interpolate", "reference trajectory is empty");
  for (std::size_t i = 1; i < reference.size(); ++i)
    if (reference[i].timestamp_us <= reference[i - 1].timestamp_us)
      throw input_error("eval::interpolate", "reference timestamps must increase strictly (pose " +
                                                 std::to_string(i) + ")");
  trajectory out;
  out.reserve(times_us.size());
  for (const std::int64_t t : times_us) {
    if (t < reference.front().timestamp_us || t > reference.back().timestamp_us)
      throw input_error("eval::interpolate",
                        "time " + std::to_string(t) + " us is outside the reference span [" +
                            std::to_string(reference.front().timestamp_us) + ", " +
                            std::to_string(reference.back().timestamp_us) + "]");
    const auto it =
        std::lower_bound(reference.begin(), reference.end(), t,
                         [](const stamped_pose& p, std::int64_t v) { return p.timestamp_us < v; });
    if (it->timestamp_us == t) {
      out.push_back(*it);
      continue;
    }
    const stamped_pose& b = *it;
    const stamped_pose& a = *(it - 1);
    const double s = static_cast<double>(t - a.timestamp_us) /
                     static_cast<double>(b.timestamp_us - a.timestamp_us);
    const Eigen::Quaterniond qa(a.pose.linear()), qb(b.pose.linear());
    stamped_pose p;
    p.timestamp_us = t;
    p.pose.linear() = qa.slerp(s, qb).toRotationMatrix();
    p.pose.translation() = (1.0 - s) * a.pose.translation() + s * b.pose.translation();
    out.push_back(p);
  }
  return out;
}

}  // namespace radar_extract::eval
