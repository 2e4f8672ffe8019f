// SPDX-License-Identifier: BSD-3-Clause
// Links the odometry target, which brings Ceres.
#include <cstdio>

#include <ceres/version.h>

#include <radar_extract/se2.hpp>

int main() {
  const radar_extract::se2 a{1.0, 2.0, 0.5};
  const radar_extract::se2 i = a * a.inverse();
  const bool ok = i.x * i.x + i.y * i.y < 1e-20;
  std::printf("odometry target with Ceres %s: %s\n", CERES_VERSION_STRING, ok ? "ok" : "FAILED");
  return ok ? 0 : 1;
}
