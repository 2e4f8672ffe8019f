// SPDX-License-Identifier: BSD-3-Clause
#include <utility>
#include <vector>

#include <doctest/doctest.h>

#include <radar_extract/cfar/peak_grouping.hpp>

namespace cfar = radar_extract::cfar;
using cs = cfar::cell_state;

namespace {
template <class G>
std::vector<std::pair<double, std::size_t>> run(const G& g, const std::vector<cs>& states,
                                                cfar::fidelity mode) {
  std::vector<double> power(100, 1.0);
  power[12] = 5.0;  // strongest of the first run
  power[31] = 9.0;
  std::vector<std::pair<double, std::size_t>> out;
  g.group(std::span<const cs>(states), 10, std::span<const double>(power), mode,
          [&](double bin, std::size_t peak) { out.emplace_back(bin, peak); });
  return out;
}
}  // namespace

TEST_CASE("mean-bin grouping: runs, skipped cells, the dropped open run") {
  // bins 10..: run 11-13, a run 20,[21 skipped],22 spanning the gap, an open run at the end
  std::vector<cs> s(25, cs::clear);
  s[1] = s[2] = s[3] = cs::detected;
  s[10] = cs::detected;
  s[11] = cs::skipped;
  s[12] = cs::detected;
  s[23] = s[24] = cs::detected;
  const auto coded = run(cfar::mean_bin_grouping{}, s, cfar::fidelity::as_coded);
  REQUIRE(coded.size() == 2);
  CHECK(coded[0].first == 12.0);
  CHECK(coded[0].second == 12);
  CHECK(coded[1].first == 21.0);  // (20 + 22) / 2: the skipped bin did not close the run
  const auto paper = run(cfar::mean_bin_grouping{}, s, cfar::fidelity::paper);
  REQUIRE(paper.size() == 3);
  CHECK(paper[2].first == 33.5);
}

TEST_CASE("run-maximum and every-bin grouping") {
  std::vector<cs> s(25, cs::clear);
  s[1] = s[2] = s[3] = cs::detected;
  s[20] = s[21] = s[22] = cs::detected;
  const auto peaks = run(cfar::run_max_grouping{}, s, cfar::fidelity::as_coded);
  REQUIRE(peaks.size() == 2);
  CHECK(peaks[0].first == 12.0);
  CHECK(peaks[1].first == 31.0);
  const auto every = run(cfar::every_bin_grouping{}, s, cfar::fidelity::as_coded);
  CHECK(every.size() == 6);
  CHECK(every.back().first == 32.0);
}

TEST_CASE("long clear stretches are skipped without missing a detection") {
  for (std::size_t at = 0; at < 40; ++at) {
    std::vector<cs> s(41, cs::clear);
    s[at] = cs::detected;
    const auto out = run(cfar::mean_bin_grouping{}, s, cfar::fidelity::as_coded);
    REQUIRE(out.size() == 1);
    CHECK(out[0].first == static_cast<double>(10 + at));
  }
}
