// SPDX-License-Identifier: BSD-3-Clause
// The odometry settings' one parameter description (ct_icp/*_settings.hpp): every key users
// typed before the settings were grouped still sets the same field the same way (checked
// against a plain hand-written reference below), text round-trips, the boolean grammar is the
// registry's, and a bad value names its key (text) or its field (code).
#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include <doctest/doctest.h>

#include <radar_extract/error.hpp>
#include <radar_extract/extractors/registry.hpp>
#include <radar_extract/odometry/settings_parameters.hpp>

namespace odo = radar_extract::odometry;
using odo::ct_icp_settings;
using radar_extract::input_error;

namespace {

struct reference_key {
  const char* key;
  const char* value;
  std::function<bool(const ct_icp_settings&)> holds;  ///< the field(s) the key must set
};

// Each key of the flat list before the grouping, a value different from its default, and the
// field it must set (the old apply_parameter, written out by hand).
std::vector<reference_key> reference_keys() {
  using s = const ct_icp_settings&;
  return {
      {"voxel_size_m", "0.5", [](s x) { return x.map.voxel_size_m == 0.5; }},
      {"map_lifetime_scans", "7", [](s x) { return x.map.map_lifetime_scans == 7; }},
      {"max_pair_distance_m", "3.5", [](s x) { return x.association.max_pair_distance_m == 3.5; }},
      {"loss", "huber", [](s x) { return x.association.loss == odo::robust_loss::huber; }},
      {"loss_scale_m", "0.25", [](s x) { return x.association.loss_scale_m == 0.25; }},
      {"interpolation", "cv",
       [](s x) { return x.prior.mode == odo::interpolation::constant_velocity; }},
      {"motion_compensation", "off", [](s x) { return !x.association.motion_compensation; }},
      {"doppler_beta", "-0.5", [](s x) { return x.association.doppler_beta == -0.5; }},
      {"qc_forward", "2", [](s x) { return x.prior.qc[0] == 2.0; }},
      {"qc_lateral", "0.5", [](s x) { return x.prior.qc[1] == 0.5; }},
      {"qc_yaw", "0.25", [](s x) { return x.prior.qc[2] == 0.25; }},
      {"min_range_m", "1.5", [](s x) { return x.association.min_range_m == 1.5; }},
      {"max_range_m", "90", [](s x) { return x.association.max_range_m == 90.0; }},
      {"min_points", "33", [](s x) { return x.fallback.min_points == 33; }},
      {"min_matches", "44", [](s x) { return x.fallback.min_matches == 44; }},
      {"max_iterations", "12", [](s x) { return x.termination.max_iterations == 12; }},
      {"solver_iterations", "5", [](s x) { return x.termination.solver_iterations == 5; }},
      {"initial_search_m", "4", [](s x) { return x.association.initial_search_m == 4.0; }},
      {"bootstrap", "no", [](s x) { return !x.prior.bootstrap; }},
      {"degeneracy_ratio", "0.1", [](s x) { return x.fallback.degeneracy_ratio == 0.1; }},
      {"degenerate_hold_heading", "0", [](s x) { return !x.fallback.degenerate_hold_heading; }},
      {"gate_reset_after", "6", [](s x) { return x.fallback.gate_reset_after == 6; }},
      {"min_points_ratio", "0.5", [](s x) { return x.fallback.min_points_ratio == 0.5; }},
      {"velocity_prior_sigma_linear", "0.7",
       [](s x) {
         return x.prior.velocity_prior_sigma[0] == 0.7 && x.prior.velocity_prior_sigma[1] == 0.7 &&
                x.prior.velocity_prior_sigma[2] == 0.05;
       }},
      {"velocity_prior_sigma_yaw", "0.2",
       [](s x) {
         return x.prior.velocity_prior_sigma[2] == 0.2 && x.prior.velocity_prior_sigma[0] == 0.3;
       }},
      {"max_velocity_change_mps", "9",
       [](s x) { return x.fallback.max_velocity_change_mps == 9.0; }},
      {"marginalize_previous", "yes", [](s x) { return x.prior.marginalize_previous; }},
      {"marginal_scale", "0.3", [](s x) { return x.prior.marginal_scale == 0.3; }},
      {"lock_previous_pose", "false", [](s x) { return !x.prior.lock_previous_pose; }},
      {"previous_pose_sigma_xy", "0.2",
       [](s x) {
         return x.prior.previous_pose_sigma[0] == 0.2 && x.prior.previous_pose_sigma[1] == 0.2 &&
                x.prior.previous_pose_sigma[2] == 0.002;
       }},
      {"previous_pose_sigma_yaw", "0.01",
       [](s x) { return x.prior.previous_pose_sigma[2] == 0.01; }},
      {"bootstrap_free_start", "on", [](s x) { return x.prior.bootstrap_free_start; }},
      {"min_iterations", "3", [](s x) { return x.termination.min_iterations == 3; }},
      {"converge_translation_m", "0.002",
       [](s x) { return x.termination.converge_translation_m == 0.002; }},
      // The old apply_parameter's conversion, to the last bit.
      {"converge_rotation_deg", "0.3",
       [](s x) { return x.termination.converge_rotation_rad == 0.3 * std::numbers::pi / 180.0; }},
      {"max_points_per_voxel", "4", [](s x) { return x.map.max_points_per_voxel == 4; }},
      {"min_point_spacing_m", "0.2", [](s x) { return x.map.min_point_spacing_m == 0.2; }},
      {"points_reference_scans", "5", [](s x) { return x.fallback.points_reference_scans == 5; }},
      {"map_point_rule", "window_centroid",
       [](s x) { return x.map.map_rule == odo::map_point_rule::window_centroid; }},
      {"map_insert_order", "median_azimuth",
       [](s x) { return x.map.insert_order == odo::map_insert_order::median_azimuth; }},
      {"initial_search_rad", "0.05", [](s x) { return x.association.initial_search_rad == 0.05; }},
      {"keep_flagged_scans_out_of_map", "0",
       [](s x) { return !x.fallback.keep_flagged_scans_out_of_map; }},
      {"reseed_map_after", "9", [](s x) { return x.fallback.reseed_map_after == 9; }},
      {"max_prior_offset_m", "1.5", [](s x) { return x.fallback.max_prior_offset_m == 1.5; }},
      {"max_prior_offset_deg", "10", [](s x) { return x.fallback.max_prior_offset_deg == 10.0; }},
      {"min_inlier_ratio", "0.6", [](s x) { return x.fallback.min_inlier_ratio == 0.6; }},
      {"strain_retry_sigmas", "2.5", [](s x) { return x.fallback.strain_retry_sigmas == 2.5; }},
      {"strain_retry_yaw_sigma_scale", "5",
       [](s x) { return x.fallback.strain_retry_yaw_sigma_scale == 5.0; }},
      {"strain_hold_sigmas", "1.5", [](s x) { return x.fallback.strain_hold_sigmas == 1.5; }},
  };
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const input_error& e) {
    return e.what();
  }
  return {};
}

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

}  // namespace

TEST_CASE("odometry settings: every key of the flat list sets the field it set before") {
  const auto refs = reference_keys();
  REQUIRE(refs.size() == 49);
  const auto names = odo::settings_parameter_names();
  for (const auto& r : refs) {
    CAPTURE(r.key);
    CHECK(std::find(names.begin(), names.end(), r.key) != names.end());
    ct_icp_settings s;
    CHECK_FALSE(r.holds(s));  // the value differs from the default: the check can fail
    odo::apply_parameter(s, r.key, r.value);
    CHECK(r.holds(s));
    CHECK_NOTHROW(s.validate());
  }
}

TEST_CASE("odometry settings: each key shows its value as text that sets the same value") {
  const auto& table = ct_icp_settings::parameters();
  ct_icp_settings changed;
  for (const auto& r : reference_keys()) odo::apply_parameter(changed, r.key, r.value);
  for (const auto& p : table) {
    CAPTURE(p.name);
    ct_icp_settings s;
    p.set(s, p.get(changed), p.name);
    CHECK(p.get(s) == p.get(changed));
  }
  // Names are unique: one description per key.
  auto names = odo::settings_parameter_names();
  std::sort(names.begin(), names.end());
  CHECK(std::adjacent_find(names.begin(), names.end()) == names.end());
}

TEST_CASE("odometry settings and the extractor registry read booleans with one grammar") {
  const auto& reg = radar_extract::extractors::registry::builtin();
  const std::vector<std::pair<std::string, bool>> spellings{
      {"true", true},   {"1", true},  {"on", true},   {"yes", true},
      {"false", false}, {"0", false}, {"off", false}, {"no", false}};
  for (const auto& spelling : spellings) {
    const std::string& text = spelling.first;
    const bool value = spelling.second;
    CAPTURE(text);
    ct_icp_settings s;
    s.prior.bootstrap = !value;
    odo::apply_parameter(s, "bootstrap", text);
    CHECK(s.prior.bootstrap == value);
    const auto resolved = reg.resolve("cen2018", "defaults", {{"multipath", text}});
    const auto it = std::find_if(resolved.begin(), resolved.end(),
                                 [](const auto& kv) { return kv.first == "multipath"; });
    REQUIRE(it != resolved.end());
    CHECK(it->second == (value ? "true" : "false"));
  }
  const std::string odo_msg = message_of([] {
    ct_icp_settings s;
    odo::apply_parameter(s, "bootstrap", "maybe");
  });
  const std::string reg_msg = message_of([&] {
    (void)reg.make("cen2018", "defaults", {{"multipath", "maybe"}});
  });
  const std::string grammar =
      "'maybe' is not a boolean (allowed: true, false, 1, 0, on, off, yes, no)";
  CHECK(has(odo_msg, "odometry parameter 'bootstrap': " + grammar));
  CHECK(has(reg_msg, "cen2018.multipath: " + grammar));
}

TEST_CASE("odometry settings: one range per field, named by key (text) or field (code)") {
  // Text: the range is checked as the value is read, naming the key typed.
  ct_icp_settings s;
  CHECK(has(message_of([&] { odo::apply_parameter(s, "max_iterations", "1001"); }),
            "odometry parameter 'max_iterations': '1001' is out of range (allowed: an integer in "
            "[1, 1000])"));
  CHECK(has(message_of([&] { odo::apply_parameter(s, "min_inlier_ratio", "1.5"); }),
            "allowed: a number in [0, 1]"));
  CHECK(has(message_of([&] { odo::apply_parameter(s, "loss", "l3"); }),
            "odometry parameter 'loss': valid: l2, cauchy, huber (not 'l3')"));
  CHECK(has(message_of([&] { odo::apply_parameter(s, "voxel", "1"); }),
            "odometry parameter 'voxel': unknown; valid: voxel_size_m, map_lifetime_scans"));
  // A program names the option as its user typed it.
  CHECK(has(message_of([&] { odo::apply_parameter(s, "voxel", "1", "--param icp.voxel"); }),
            "--param icp.voxel: unknown; valid: voxel_size_m, map_lifetime_scans"));
  CHECK(has(message_of([&] { odo::apply_parameter(s, "loss", "l3", "--param icp.loss"); }),
            "--param icp.loss: valid: l2, cauchy, huber (not 'l3')"));
  // Code: the same ranges, by validate(), naming the field.
  s = {};
  s.termination.max_iterations = 1001;
  CHECK(has(message_of([&] { s.validate(); }),
            "ct_icp::settings.max_iterations: '1001' is out of range (allowed: an integer in [1, "
            "1000])"));
  s = {};
  s.fallback.min_inlier_ratio = 1.5;
  CHECK(has(message_of([&] { s.validate(); }),
            "ct_icp::settings.min_inlier_ratio: '1.5' is out of range (allowed: a number in [0, "
            "1])"));
  s = {};
  s.prior.velocity_prior_sigma[1] = -1.0;  // the second entry of the `_linear` key
  CHECK(has(message_of([&] { s.validate(); }), "velocity_prior_sigma_linear"));
  s = {};
  s.association.max_range_m = 1.0;  // below min_range_m: a rule joining two fields
  CHECK(has(message_of([&] { s.validate(); }), "min_range_m/max_range_m"));
  s = {};
  CHECK(message_of([&] { s.validate(); }).empty());
}

TEST_CASE("odometry settings: the help text lists every key with its range and default") {
  const std::string help = odo::settings_help("icp.");
  for (const auto& name : odo::settings_parameter_names()) CHECK(has(help, "icp." + name + " "));
  CHECK(has(help, "an integer in [1, 1000]; default: 30)"));
  CHECK(has(help, "one of azimuth, latest_azimuth, strongest, median_azimuth; default: azimuth)"));
  CHECK(has(help, "true|false (also 1|0, on|off, yes|no); default: true)"));
}
