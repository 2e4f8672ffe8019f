// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// Plain helpers shared by the line-by-line reference ports of the authors' code.
#include <cstddef>

#include <radar_extract/extractors/fidelity.hpp>

namespace radar_extract::test::reference {

/// The authors' column limits: mincol = minr/res + lead, maxcol = maxr/res - trail (doubles),
/// reset when outside [0, cols]. Paper mode: the bins whose range lies in [min, max].
struct plain_limits {
  double mincol;
  double maxcol;
};

inline plain_limits coded_limits(double minr, double maxr, double res, std::size_t bins,
                                 double lead = 0.0, double trail = 0.0) {
  const auto cols = static_cast<double>(bins);
  double mincol = minr / res + lead;
  if (mincol > cols || mincol < 0) mincol = 0;
  double maxcol = maxr / res - trail;
  if (maxcol > cols || maxcol < 0) maxcol = cols;
  return {mincol, maxcol};
}

/// Whether bin j is tested: as coded `int(mincol) <= j < maxcol`; paper: range in [min, max].
inline bool in_window(extractors::fidelity mode, int j, const plain_limits& lim, double minr,
                      double maxr, double res, double off) {
  if (mode == extractors::fidelity::as_coded)
    return j >= static_cast<int>(lim.mincol) && j < lim.maxcol;
  const double range = j * res + off;
  return range >= minr - 1e-12 && range <= maxr + 1e-12;
}

/// BORDER_REFLECT_101 written out.
inline int reflect101(int i, int n) {
  if (n == 1) return 0;
  while (i < 0 || i >= n) {
    if (i < 0) i = -i;
    if (i >= n) i = 2 * n - 2 - i;
  }
  return i;
}

}  // namespace radar_extract::test::reference
