// SPDX-License-Identifier: BSD-3-Clause
// Compiling this file is the test: every shipped policy and extractor with settings declares
// its text parameters itself (DeclaresParameters, radar_extract/parameter.hpp), the policies
// without settings declare none, and a look-alike whose parameters() returns another type's
// table is refused. The registry builds its entries from these declarations alone.
#include <radar_extract/cfar/variants.hpp>
#include <radar_extract/extractors/cen2018.hpp>
#include <radar_extract/extractors/cen2019.hpp>
#include <radar_extract/extractors/cfear.hpp>
#include <radar_extract/extractors/k_strongest.hpp>
#include <radar_extract/parameter.hpp>

namespace cfar = radar_extract::cfar;
namespace ex = radar_extract::extractors;
using radar_extract::DeclaresParameters;

namespace {
struct wrong_table {
  double x = 0.0;
  static radar_extract::parameter_table<cfar::range_gate> parameters() { return {}; }
};
struct instance_only {
  double x = 0.0;
  [[nodiscard]] radar_extract::parameter_table<instance_only> parameters() const { return {}; }
};
}  // namespace

// The policies with settings.
static_assert(DeclaresParameters<cfar::reference_window>);
static_assert(DeclaresParameters<cfar::range_gate>);
static_assert(DeclaresParameters<cfar::scaled_threshold>);
static_assert(DeclaresParameters<cfar::affine_threshold>);
static_assert(DeclaresParameters<cfar::interference_switching>);
static_assert(DeclaresParameters<cfar::variability_index>);
static_assert(DeclaresParameters<cfar::order_statistic>);
static_assert(DeclaresParameters<cfar::trimmed_mean>);
static_assert(DeclaresParameters<cfar::minimum_selected>);
// The cell averages have no settings of their own.
static_assert(!DeclaresParameters<cfar::cell_average>);
static_assert(!DeclaresParameters<cfar::greatest_of>);
static_assert(!DeclaresParameters<cfar::smallest_of>);
// Every composed detector and every other extractor.
static_assert(DeclaresParameters<cfar::ca_cfar> && DeclaresParameters<cfar::cago_cfar> &&
              DeclaresParameters<cfar::caso_cfar> && DeclaresParameters<cfar::is_cfar> &&
              DeclaresParameters<cfar::vi_cfar> && DeclaresParameters<cfar::os_cfar> &&
              DeclaresParameters<cfar::tm_cfar> && DeclaresParameters<cfar::msca_cfar> &&
              DeclaresParameters<cfar::bfar>);
static_assert(DeclaresParameters<ex::k_strongest> && DeclaresParameters<ex::cen2018> &&
              DeclaresParameters<ex::cen2019> && DeclaresParameters<ex::cfear>);
// Look-alikes.
static_assert(!DeclaresParameters<wrong_table>);
static_assert(!DeclaresParameters<instance_only>);
