// SPDX-License-Identifier: BSD-3-Clause
// libFuzzer target: simulate's user scenes (examples/simulate/scene_json.hpp). The input is the
// JSON text. Only input_error may escape; a scene that loads is bounded (its drive and clusters
// are refused above their limits before allocating) and reports a consistent scan count.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include <nlohmann/json.hpp>

#include <radar_extract/error.hpp>
#include <radar_extract/sim/sensor_profile.hpp>

#include "scene_json.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 65536) return 0;
  const nlohmann::json j = nlohmann::json::parse(data, data + size, nullptr, false);
  if (j.is_discarded()) return 0;  // not JSON: simulate reports that before parsing the scene
  static const auto sensor = radar_extract::sim::profile_f2();
  try {
    const auto seq = scene_json::scene_from_json(j, "fuzz.json", sensor, 1, 4);
    if (seq.size() > 4) std::abort();  // --frames bounds the sequence
  } catch (const radar_extract::input_error&) {
  }
  return 0;
}
