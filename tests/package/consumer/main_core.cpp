// SPDX-License-Identifier: BSD-3-Clause
// Uses only the core target: vocabulary types and the unit conventions.
#include <cstdio>

#include <radar_extract/concepts.hpp>
#include <radar_extract/units.hpp>
#include <radar_extract/version.hpp>

int main() {
  radar_extract::polar_scan<std::uint8_t> scan(8, 16, 0.0432);
  scan.at(3, 5) = 200;
  const auto& power = radar_extract::units::byte_lookup<radar_extract::units::domain::decibel>();
  const bool ok = scan.view().at(3, 5) == 200 && power[200] == 100.0;
  std::printf("radar_extract %d.%d.%d core: %s\n", radar_extract::version_major,
              radar_extract::version_minor, radar_extract::version_patch, ok ? "ok" : "FAILED");
  return ok ? 0 : 1;
}
