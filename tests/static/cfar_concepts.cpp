// SPDX-License-Identifier: BSD-3-Clause
// Compiling this file is the test: every shipped CFAR policy models exactly the hooks of its
// row in the tables below (each row checks every concept, positively and negatively), and
// policies written here without the declarations model none of them. The detector picks its
// strategy from these concepts alone (docs/cfar.md), so this is the table of who gets which
// fast path.
#include <array>
#include <cstdint>
#include <span>
#include <type_traits>

#include <radar_extract/cfar/concepts.hpp>
#include <radar_extract/cfar/detector_law.hpp>
#include <radar_extract/cfar/identity_law.hpp>
#include <radar_extract/cfar/peak_grouping.hpp>
#include <radar_extract/cfar/variants.hpp>

namespace cfar = radar_extract::cfar;

namespace {

// ---- estimators ----------------------------------------------------------------------------

/// The estimator hooks of E (bound rule B for the hooks that take the detector's rule).
struct estimator_hooks {
  bool running_sums = false;  ///< RunningSumEstimator
  bool divided_sums = false;  ///< DividedSumEstimator
  bool square_sums = false;   ///< SquareSumEstimator
  bool ranked = false;        ///< RankedEstimator
  bool row = false;           ///< RowEstimator
  bool rule_aware = false;    ///< RuleAwareRowEstimator
  bool decides_rows = false;  ///< RowDecidingEstimator
  bool authors_ties = false;  ///< AuthorsFloatTies
  bool guard = false;         ///< ChoosesGuard
  bool validates = false;     ///< ValidatesWindow
  constexpr bool operator==(const estimator_hooks&) const = default;
};
template <class E, class B = cfar::scaled_threshold::bound>
constexpr estimator_hooks hooks_of() {
  static_assert(cfar::ClutterEstimator<E>);
  return {cfar::RunningSumEstimator<E>,
          cfar::DividedSumEstimator<E>,
          cfar::SquareSumEstimator<E>,
          cfar::RankedEstimator<E>,
          cfar::RowEstimator<E>,
          cfar::RuleAwareRowEstimator<E, B>,
          cfar::RowDecidingEstimator<E, B>,
          cfar::AuthorsFloatTies<E>,
          cfar::ChoosesGuard<E>,
          cfar::ValidatesWindow<E>};
}

static_assert(hooks_of<cfar::cell_average>() ==
              estimator_hooks{.running_sums = true, .divided_sums = true});
static_assert(hooks_of<cfar::greatest_of>() ==
              estimator_hooks{.running_sums = true, .divided_sums = true});
static_assert(hooks_of<cfar::smallest_of>() ==
              estimator_hooks{.running_sums = true, .divided_sums = true});
static_assert(hooks_of<cfar::order_statistic>() ==
              estimator_hooks{
                  .ranked = true, .authors_ties = true, .guard = true, .validates = true});
static_assert(hooks_of<cfar::trimmed_mean>() ==
              estimator_hooks{.ranked = true, .guard = true, .validates = true});
static_assert(hooks_of<cfar::minimum_selected>() ==
              estimator_hooks{.row = true, .decides_rows = true, .validates = true});
static_assert(hooks_of<cfar::interference_switching>() ==
              estimator_hooks{.row = true, .decides_rows = true, .validates = true});
static_assert(hooks_of<cfar::variability_index>() == estimator_hooks{.running_sums = true,
                                                                     .square_sums = true,
                                                                     .row = true,
                                                                     .rule_aware = true,
                                                                     .decides_rows = true,
                                                                     .validates = true});
// VI's rule hooks take any rule (they decline at run time what they cannot use)
static_assert(hooks_of<cfar::variability_index, cfar::affine_threshold::bound>() ==
              hooks_of<cfar::variability_index>());

/// Only the generic form: no hook at all.
struct plain_estimator {
  [[nodiscard]] double estimate(const cfar::reference_cells& c) const { return c.cut; }
};
static_assert(hooks_of<plain_estimator>() == estimator_hooks{});

/// Sums of squares without the declaration: the detector could not know from_sums reads them.
struct undeclared_squares {
  [[nodiscard]] double estimate(const cfar::reference_cells& c) const { return c.cut; }
  [[nodiscard]] double from_sums(const cfar::window_sums& s) const { return s.lag_sq; }
};
static_assert(hooks_of<undeclared_squares>() == estimator_hooks{.running_sums = true});

/// A divisor without naming the combination: from_sums stays a black box.
struct undeclared_combination {
  [[nodiscard]] double estimate(const cfar::reference_cells& c) const { return c.cut; }
  [[nodiscard]] double divisor(std::size_t n) const { return static_cast<double>(n); }
  [[nodiscard]] double from_sums(const cfar::window_sums& s) const { return s.lag / 2.0; }
};
static_assert(hooks_of<undeclared_combination>() == estimator_hooks{.running_sums = true});

/// A decide_row without `decides_rows = true` is not called.
struct undeclared_row_decider {
  [[nodiscard]] double estimate(const cfar::reference_cells& c) const { return c.cut; }
  void estimate_row(const cfar::row_context& /*r*/, std::span<double> /*z*/) const {}
  template <class Rule, class Decide>
  bool decide_row(const cfar::row_context& /*r*/, const Rule& /*rule*/,
                  std::span<cfar::cell_state> /*s*/, Decide&& /*d*/) const {
    return false;
  }
};
static_assert(hooks_of<undeclared_row_decider>() == estimator_hooks{.row = true});

/// `decides_rows = false` opts out.
struct declined_row_decider : undeclared_row_decider {
  static constexpr bool decides_rows = false;
};
static_assert(hooks_of<declined_row_decider>() == estimator_hooks{.row = true});

static_assert(!cfar::ClutterEstimator<int>);
static_assert(!cfar::ClutterEstimator<cfar::square_law>);

// ---- detector laws -------------------------------------------------------------------------

template <class L>
constexpr std::array<bool, 2> law_hooks() {
  return {cfar::DetectorLaw<L>, cfar::MonotoneLaw<L>};
}
constexpr std::array<bool, 2> monotone_law{true, true};
static_assert(law_hooks<cfar::square_law>() == monotone_law);
static_assert(law_hooks<cfar::linear_law>() == monotone_law);
static_assert(law_hooks<cfar::log_law>() == monotone_law);
static_assert(law_hooks<cfar::identity_law>() == monotone_law);

/// A law that does not declare monotonicity gets no histogram path.
struct undeclared_law {
  [[nodiscard]] static double power(double b) noexcept { return b; }
  [[nodiscard]] static const std::array<double, 256>& table() {
    return cfar::identity_law::table();
  }
};
static_assert(law_hooks<undeclared_law>() == std::array<bool, 2>{true, false});
static_assert(law_hooks<cfar::cell_average>() == std::array<bool, 2>{false, false});

// ---- threshold rules -----------------------------------------------------------------------

/// The bound-rule hooks of B: BoundRule, LevelRule, LinearRule, MonotoneRule.
template <class B>
constexpr std::array<bool, 4> rule_hooks() {
  return {cfar::BoundRule<B>, cfar::LevelRule<B>, cfar::LinearRule<B>, cfar::MonotoneRule<B>};
}
constexpr std::array<bool, 4> linear_with_level{true, true, true, true};
static_assert(cfar::ThresholdRule<cfar::scaled_threshold, cfar::square_law>);
static_assert(cfar::ThresholdRule<cfar::affine_threshold, cfar::log_law>);
static_assert(rule_hooks<cfar::bound_rule_t<cfar::scaled_threshold, cfar::square_law>>() ==
              linear_with_level);
static_assert(rule_hooks<cfar::bound_rule_t<cfar::affine_threshold, cfar::square_law>>() ==
              linear_with_level);
static_assert(rule_hooks<cfar::bound_rule_t<cfar::affine_threshold, cfar::linear_law>>() ==
              linear_with_level);

/// Decides only: the plain per-cell decisions, no pre-screen, no vectorised loop.
struct opaque_bound {
  [[nodiscard]] cfar::cell_state decide(double cut, double z) const noexcept {
    return cut > 2.0 * z ? cfar::cell_state::detected : cfar::cell_state::clear;
  }
};
static_assert(rule_hooks<opaque_bound>() == std::array<bool, 4>{true, false, false, false});

/// Declared monotone (the OS/TM pre-screen) but not linear (no VI screen, no linear loop).
struct monotone_bound : opaque_bound {
  static constexpr bool is_monotone = true;
};
static_assert(rule_hooks<monotone_bound>() == std::array<bool, 4>{true, false, false, true});

/// Linear without `level`: S for near ties comes from the form.
struct linear_bound : opaque_bound {
  [[nodiscard]] cfar::linear_form linear() const noexcept { return {2.0, 0.0, false}; }
};
static_assert(rule_hooks<linear_bound>() == std::array<bool, 4>{true, false, true, true});

/// `linear()` of another type is not the declaration.
struct wrong_linear : opaque_bound {
  [[nodiscard]] double linear() const noexcept { return 2.0; }
};
static_assert(rule_hooks<wrong_linear>() == std::array<bool, 4>{true, false, false, false});
static_assert(rule_hooks<int>() == std::array<bool, 4>{false, false, false, false});

// ---- groupings, windows, gates -------------------------------------------------------------

template <class G>
constexpr std::array<bool, 2> grouping_hooks() {
  return {cfar::PeakGrouping<G>, cfar::DetectedPowerGrouping<G>};
}
constexpr std::array<bool, 2> detected_power_only{true, true};
static_assert(grouping_hooks<cfar::mean_bin_grouping>() == detected_power_only);
static_assert(grouping_hooks<cfar::run_max_grouping>() == detected_power_only);
static_assert(grouping_hooks<cfar::every_bin_grouping>() == detected_power_only);

/// Reads power it does not declare: every row is converted for it.
struct undeclared_grouping {
  template <class Emit>
  void group(std::span<const cfar::cell_state> /*s*/, std::size_t /*first*/,
             std::span<const double> /*p*/, cfar::fidelity /*m*/, Emit&& /*emit*/) const {}
};
static_assert(grouping_hooks<undeclared_grouping>() == std::array<bool, 2>{true, false});
static_assert(grouping_hooks<cfar::range_gate>() == std::array<bool, 2>{false, false});

static_assert(cfar::Window<cfar::reference_window> && !cfar::Window<cfar::range_gate>);
static_assert(cfar::RangeGate<cfar::range_gate> && !cfar::RangeGate<cfar::reference_window>);

// ---- the priority list: which strategy decides which detector -----------------------------

namespace st = cfar::strategy;
template <class D, class Sample = std::uint8_t>
using strategy_of = typename D::template strategy_for<Sample>;
template <class D, class Sample = std::uint8_t>
using job_of = typename D::template job_for<Sample>;
template <template <class> class S, class D, class Sample = std::uint8_t>
constexpr bool runs = std::is_same_v<strategy_of<D, Sample>, S<job_of<D, Sample>>>;

template <class D, class Sample = std::uint8_t>
constexpr bool runs_sums =
    std::is_same_v<strategy_of<D, Sample>,
                   st::running_sums<job_of<D, Sample>, cfar::mean_bin_grouping>>;
static_assert(runs_sums<cfar::ca_cfar> && runs_sums<cfar::cago_cfar> &&
              runs_sums<cfar::caso_cfar> && runs_sums<cfar::bfar> &&
              runs_sums<cfar::ca_cfar, float>);
static_assert(runs<st::row_estimator, cfar::vi_cfar> && runs<st::row_estimator, cfar::is_cfar> &&
              runs<st::row_estimator, cfar::msca_cfar, float>);
static_assert(std::is_same_v<strategy_of<cfar::os_cfar>,
                             st::ranked_histogram<job_of<cfar::os_cfar>, cfar::mean_bin_grouping>>);
static_assert(std::is_same_v<strategy_of<cfar::tm_cfar>,
                             st::ranked_histogram<job_of<cfar::tm_cfar>, cfar::mean_bin_grouping>>);
static_assert(runs<st::sorted_window, cfar::os_cfar, float> &&
              runs<st::sorted_window, cfar::tm_cfar, float>);
// a law without `is_monotone`: no histogram on bytes
static_assert(runs<st::sorted_window,
                   cfar::detector<cfar::order_statistic, cfar::scaled_threshold, undeclared_law>>);
// squares declared, no row pass: block sums; no hook: the definition
struct declared_squares : undeclared_squares {
  static constexpr bool needs_squares = true;
};
static_assert(runs<st::block_sums, cfar::detector<declared_squares>>);
static_assert(runs<st::per_cell, cfar::detector<plain_estimator>> &&
              runs<st::per_cell, cfar::detector<plain_estimator>, float>);
// the authors' float ties: OS as coded with the authors' rule and law only
static_assert(
    cfar::os_cfar::authors_ties && !cfar::tm_cfar::authors_ties &&
    !cfar::detector<cfar::order_statistic, cfar::affine_threshold>::authors_ties &&
    !cfar::detector<cfar::order_statistic, cfar::scaled_threshold, cfar::linear_law>::authors_ties);

}  // namespace
