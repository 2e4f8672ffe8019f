// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <array>
#include <optional>
#include <span>
#include <string_view>

namespace radar_extract::eval {

/// One extractor's row of the paper's Table I ("The Finer Points", Boreas testing sequences).
struct paper_result {
  std::string_view extractor;   ///< registry name
  std::string_view parameters;  ///< the tuned parameters as printed
  double ate_percent;           ///< average translational error (%)
  double are_milli_deg_m;       ///< average rotational error (1e-3 deg/m)
  double runtime_ms;            ///< average single-thread extraction runtime
  double points;                ///< average points per scan
};

/// @brief The paper's Table I for firmware "F1" (0.0596 m/bin) or "F2" (0.04381 m/bin), in
/// the registry's order; empty for any other name. The figures are averages over the six
/// testing sequences of `paper_testing_dates`.
[[nodiscard]] inline std::span<const paper_result> paper_table_one(std::string_view firmware) {
  static constexpr std::array<paper_result, 13> f1{{
      {"ca", "T=35", 1.87, 5.57, 25.04, 863},
      {"cago", "T=25", 1.89, 5.62, 25.21, 919},
      {"caso", "T=400", 1.29, 3.96, 25.42, 1203},
      {"is", "T=15, alpha=0.075", 1.84, 5.59, 63.95, 1046},
      {"vi", "T=400, V=5", 1.32, 4.08, 47.17, 1208},
      {"os", "T=120", 1.47, 4.46, 124.24, 1265},
      {"tm", "T=100, N_T=30", 1.62, 4.85, 164.01, 1020},
      {"msca", "T=100, M=8", 1.53, 4.85, 40.18, 1091},
      {"bfar", "T=15, b=19.13", 1.47, 4.40, 24.27, 868},
      {"kstrong", "k=5", 1.37, 4.07, 20.71, 1498},
      {"cen2018", "w_b=10, z_q=2.75", 1.81, 4.26, 38.36, 604},
      {"cen2019", "l_max=400", 1.82, 5.08, 89.45, 350},
      {"cfear", "k=20, r=0.5", 1.31, 3.81, 50.29, 445},
  }};
  static constexpr std::array<paper_result, 13> f2{{
      {"ca", "T=55", 1.33, 4.01, 35.81, 1023},
      {"cago", "T=50", 1.34, 3.98, 36.98, 926},
      {"caso", "T=3700", 1.39, 3.91, 39.86, 859},
      {"is", "T=5, alpha=0.003", 1.43, 4.28, 94.06, 1061},
      {"vi", "T=2000, V=5", 1.48, 4.25, 61.28, 1129},
      {"os", "T=1000", 1.31, 3.91, 181.13, 989},
      {"tm", "T=1050, N_T=44", 1.31, 3.93, 221.88, 953},
      {"msca", "T=400, M=10", 1.49, 4.58, 54.37, 1133},
      {"bfar", "T=12.5, b=38.25", 1.24, 3.67, 35.29, 1033},
      {"kstrong", "k=3", 1.03, 2.85, 26.27, 750},
      {"cen2018", "w_b=6, z_q=2", 1.11, 3.02, 53.43, 803},
      {"cen2019", "l_max=300", 1.87, 5.37, 263.37, 251},
      {"cfear", "k=20, r=0.5", 1.51, 4.36, 64.44, 439},
  }};
  if (firmware == "F1") return f1;
  if (firmware == "F2") return f2;
  return {};
}

/// The paper's row for `extractor` on `firmware`, if Table I has one.
[[nodiscard]] inline std::optional<paper_result> paper_result_of(std::string_view firmware,
                                                                 std::string_view extractor) {
  for (const auto& r : paper_table_one(firmware))
    if (r.extractor == extractor) return r;
  return std::nullopt;
}

/// The paper's "Average Performance" row (ATE, ARE, runtime, points) for `firmware`.
[[nodiscard]] inline std::optional<paper_result> paper_average(std::string_view firmware) {
  if (firmware == "F1") return paper_result{"average", "", 1.59, 4.66, 56.79, 952};
  if (firmware == "F2") return paper_result{"average", "", 1.37, 4.01, 89.86, 873};
  return std::nullopt;
}

/// The dates of the six Boreas testing sequences of Table I for `firmware` (empty otherwise).
[[nodiscard]] inline std::span<const std::string_view> paper_testing_dates(
    std::string_view firmware) {
  static constexpr std::array<std::string_view, 6> f1{"2020-12-04", "2021-01-26", "2021-02-09",
                                                      "2021-03-09", "2021-06-29", "2021-09-08"};
  static constexpr std::array<std::string_view, 6> f2{"2021-11-02", "2021-11-06", "2021-11-14",
                                                      "2021-11-16", "2021-11-23", "2021-11-28"};
  if (firmware == "F1") return f1;
  if (firmware == "F2") return f2;
  return {};
}

}  // namespace radar_extract::eval
