// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numbers>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Eigenvalues>

#include <radar_extract/concepts.hpp>
#include <radar_extract/error.hpp>
#include <radar_extract/extractors/detail/columns.hpp>
#include <radar_extract/extractors/detail/range_parameters.hpp>
#include <radar_extract/extractors/detail/top_k.hpp>
#include <radar_extract/extractors/fidelity.hpp>
#include <radar_extract/parameter.hpp>
#include <radar_extract/point_cloud.hpp>
#include <radar_extract/polar_scan.hpp>

namespace radar_extract::extractors {

/// @brief CFEAR feature filtering (paper §III-13; vtr3 `CFEAR_KStrong`):
/// 1. K-strongest (`k`, `z_min` on z = b/255) to Cartesian points P_f; as coded in the authors'
///    order and with their tie-break (their unstable std::sort, see k_strongest), in paper
///    fidelity the nearer bin wins ties;
/// 2. a Cartesian grid; for each occupied cell centre, the P_f within `r` of it;
/// 3. reject neighbourhoods of fewer than 6 points and degenerate ones
///    (`lambda_max / lambda_min > 1e6` of the unbiased 2x2 covariance);
/// 4. one point per surviving cell: the neighbourhood mean, with `range = |mean|`,
///    `azimuth = atan2` wrapped to [0, 2 pi) and a timestamp interpolated between the azimuths
///    that bracket it. `intensity` is the neighbourhood's mean sample (byte scale).
///
/// `as_coded`: grid 0.5 m whatever `r` and `f`, cell index `int(x / 0.5)` truncating toward zero
/// (cell 0 spans (-0.5, 0.5); centre `idx*0.5 + 0.25`), float arithmetic as in the code, the
/// eigenvalue test only (an all-zero covariance passes, as it does there), the out-of-bounds
/// azimuth read guarded. `paper`: grid `r/f` with floor cells and true centres, double
/// arithmetic, and additionally a neighbourhood whose points all come from one azimuth is
/// rejected ("lined up along an azimuth"), as is any non-positive smallest eigenvalue.
struct cfear {
  std::size_t k = 20;   ///< K-strongest points per azimuth (Table I: 20)
  double z_min = 0.35;  ///< static floor on z = b/255
  double r = 0.5;       ///< neighbourhood radius in metres (Table I: 0.5)
  double f = 1.0;       ///< paper-mode resampling factor: grid side r/f
  double min_range_m = 2.0;
  double max_range_m = 80.0;
  fidelity mode = fidelity::as_coded;

  /// Text parameters: `k`, `z_min`, `r`, `f`, then the range gate and `fidelity`.
  [[nodiscard]] static parameter_table<cfear> parameters() {
    using X = cfear;
    parameter_table<X> t{
        count_parameter<X>("k", "K-strongest points per azimuth", &X::k),
        real_parameter<X>("z_min", "static floor on z = b/255", &X::z_min),
        real_parameter<X>("r", "neighbourhood radius (m)", &X::r, positive_metres),
        real_parameter<X>("f", "paper: resampling factor, grid r/f (unused as coded)", &X::f,
                          positive_metres)};
    for (auto& p : detail::range_parameters<X>()) t.push_back(std::move(p));
    return t;
  }

  static constexpr std::size_t min_points = 6;    ///< fewer points: rejected
  static constexpr double max_condition = 10e5;   ///< lambda_max/lambda_min above: rejected
  static constexpr float as_coded_grid_m = 0.5F;  ///< vtr3's hard-coded grid

  /// Throws input_error naming the first bad parameter.
  void validate() const {
    if (k == 0 || k > 100000) throw input_error("cfear.k", "must be in 1..100000");
    if (!(z_min >= 0.0 && z_min <= 1.0))
      throw input_error("cfear.z_min", "must be a normalised value in [0, 1]");
    if (!(r > 0.0 && r < 1e6)) throw input_error("cfear.r", "must be a positive radius in metres");
    if (!(f > 0.0 && f < 1e6)) throw input_error("cfear.f", "must be a positive factor");
    detail::check_range_limits("cfear", min_range_m, max_range_m);
  }

  [[nodiscard]] bool passes(double sample) const noexcept {
    return static_cast<float>(sample / 255.0) >= static_cast<float>(z_min);
  }

  /// Appends the points of `scan` to `out` (sorted by azimuth index, then range).
  template <ScanSample Sample>
  void extract(const polar_scan_view<Sample>& scan, point_cloud& out) const;

  /// Interpolated timestamp and bracketing azimuth index of an angle in [0, 2 pi), following
  /// the vtr3 procedure (index guess from an even spacing, one step either way) with the
  /// out-of-bounds read `azimuth[rows]` guarded and equal bracketing angles handled.
  template <ScanSample Sample>
  [[nodiscard]] static std::pair<std::int64_t, std::size_t> interpolate_time(
      const polar_scan_view<Sample>& scan, double angle);
};

template <ScanSample Sample>
std::pair<std::int64_t, std::size_t> cfear::interpolate_time(const polar_scan_view<Sample>& scan,
                                                             double angle) {
  const auto rows = static_cast<long>(scan.azimuth_count);
  const auto az = [&](long i) {
    return i < rows ? scan.azimuths_rad[static_cast<std::size_t>(i)]
                    : std::numeric_limits<double>::infinity();
  };
  long index =
      static_cast<long>(std::floor(angle * static_cast<double>(rows) / (2 * std::numbers::pi))) %
      rows;
  double a1 = az(index);
  double a2 = az(index + 1);
  if (a1 > angle && index >= 1) {
    --index;
    a1 = az(index);
    a2 = az(index + 1);
  }
  if (a2 < angle && index < rows - 1) {
    ++index;
    a1 = az(index);
    a2 = az(index + 1);
  }
  const auto& times = scan.timestamps_us;
  if (index <= 0) return {times[0], 0};
  if (index >= rows - 1)
    return {times[static_cast<std::size_t>(rows - 1)], static_cast<std::size_t>(rows - 1)};
  const std::int64_t t1 = times[static_cast<std::size_t>(index)];
  const std::int64_t t2 = times[static_cast<std::size_t>(index + 1)];
  if (!(a2 != a1)) return {t1, static_cast<std::size_t>(index)};
  const double t =
      static_cast<double>(t1) + static_cast<double>(t2 - t1) * (angle - a1) / (a2 - a1);
  return {static_cast<std::int64_t>(t), static_cast<std::size_t>(index)};
}

namespace detail {

/// Per-thread scratch of CFEAR, reused from scan to scan (no allocation once warmed up).
struct cfear_workspace {
  struct point {
    double x;
    double y;
    float intensity;
    std::uint32_t azimuth;
  };
  std::vector<point> pf;                        ///< K-strongest points, in the authors' P_f order
  std::vector<std::pair<long, long>> cells;     ///< occupied grid cells, unique
  std::vector<std::pair<long, long>> slot_key;  ///< open-addressing set of cells
  std::vector<std::uint32_t> slot_stamp;        ///< slot in use when equal to `stamp`
  std::uint32_t stamp = 0;
  std::vector<std::uint32_t> bucket_of;  ///< dense bucket index of each point
  std::vector<std::uint32_t> start;      ///< CSR: first point of each bucket (+1 end)
  std::vector<std::uint32_t> order;      ///< P_f indices grouped by bucket, P_f order within
  std::vector<std::uint32_t> members;
  std::vector<ranked_bin<std::uint8_t>> top8;
  std::vector<ranked_bin<float>> topf;
  std::vector<ranked_bin<std::uint8_t>> all8;  ///< a row's passing bins (the authors' sort)
  std::vector<ranked_bin<float>> allf;
};

/// This thread's CFEAR workspace.
[[nodiscard]] inline cfear_workspace& cfear_scratch() {
  thread_local cfear_workspace w;
  return w;
}

/// Mixes a cell's coordinates into a table index.
[[nodiscard]] inline std::size_t cell_hash(long gx, long gy) noexcept {
  const auto h = (static_cast<std::uint64_t>(gx) * 0x9E3779B97F4A7C15ULL) ^
                 (static_cast<std::uint64_t>(gy) * 0xC2B2AE3D27D4EB4FULL);
  return static_cast<std::size_t>(h ^ (h >> 29));
}

}  // namespace detail

template <ScanSample Sample>
void cfear::extract(const polar_scan_view<Sample>& scan, point_cloud& out) const {
  validate();
  if (scan.empty()) return;
  const auto cols = detail::plain_columns(mode, min_range_m, max_range_m, scan.range_resolution,
                                          scan.range_offset, scan.bin_count);
  if (cols.empty()) return;
  const bool coded = mode == fidelity::as_coded;
  auto& ws = detail::cfear_scratch();
  // 1. K-strongest, best first per row (the order the authors' sort leaves, ties aside).
  auto& pf = ws.pf;
  pf.clear();
  {
    const int floor_byte = detail::smallest_passing_byte([this](double v) { return passes(v); });
    if (std::is_same_v<Sample, std::uint8_t> && floor_byte > 255) return;
    const auto byte_floor = static_cast<std::uint8_t>(floor_byte > 255 ? 255 : floor_byte);
    auto& top = [&]() -> auto& {
      if constexpr (std::is_same_v<Sample, std::uint8_t>) {
        return ws.top8;
      } else {
        return ws.topf;
      }
    }
    ();
    auto& all = [&]() -> auto& {
      if constexpr (std::is_same_v<Sample, std::uint8_t>) {
        return ws.all8;
      } else {
        return ws.allf;
      }
    }
    ();
    top.reserve(k + 1);
    const auto res_f = static_cast<float>(scan.range_resolution);
    const auto key = [](Sample v) { return static_cast<float>(static_cast<double>(v) / 255.0); };
    for (std::size_t a = 0; a < scan.azimuth_count; ++a) {
      const Sample* row = scan.row(a).data();
      const bool tied = detail::top_k_row(
          row, cols, k, byte_floor, [this](double v) { return passes(v); }, top);
      // As coded, P_f is in the authors' order (their float sums follow it): a row with equal
      // values among its selection, or a tied cut, takes their own sort (see k_strongest);
      // elsewhere (value desc) is that order.
      bool equal_values = false;
      for (std::size_t i = 1; i < top.size() && !equal_values; ++i)
        equal_values = top[i].value == top[i - 1].value;
      if (coded && (tied || equal_values || !std::is_same_v<Sample, std::uint8_t>))
        detail::authors_top_k_row(row, cols, k, byte_floor, key, static_cast<float>(z_min), all,
                                  top);
      const double az = scan.azimuths_rad[a];
      const double c = std::cos(az);
      const double s = std::sin(az);
      for (const auto& e : top) {
        double x = 0.0;
        double y = 0.0;
        if (coded) {  // (int * float res + double offset) * cos, stored as float
          const double rho =
              static_cast<double>(static_cast<float>(e.bin) * res_f) + scan.range_offset;
          x = static_cast<double>(static_cast<float>(rho * c));
          y = static_cast<double>(static_cast<float>(rho * s));
        } else {
          const double rho = scan.range_of_bin(static_cast<double>(e.bin));
          x = rho * c;
          y = rho * s;
        }
        pf.push_back({x, y, static_cast<float>(e.value), static_cast<std::uint32_t>(a)});
      }
    }
  }
  if (pf.empty()) return;
  const std::size_t np = pf.size();
  // 2. occupied cells, unique (an open-addressing set; the order does not matter, the output
  // is sorted).
  const double grid = coded ? static_cast<double>(as_coded_grid_m) : r / f;
  {
    std::size_t cap = 16;
    while (cap < 2 * np) cap *= 2;
    if (ws.slot_key.size() < cap) {
      ws.slot_key.assign(cap, {});
      ws.slot_stamp.assign(cap, 0);
      ws.stamp = 0;
    }
    cap = ws.slot_key.size();
    if (++ws.stamp == 0) {  // wrapped: clear once every 2^32 scans
      std::fill(ws.slot_stamp.begin(), ws.slot_stamp.end(), 0U);
      ws.stamp = 1;
    }
    ws.cells.clear();
    for (const auto& p : pf) {
      long gx = 0;
      long gy = 0;
      if (coded) {
        gx = static_cast<long>(static_cast<float>(p.x) / as_coded_grid_m);
        gy = static_cast<long>(static_cast<float>(p.y) / as_coded_grid_m);
      } else {
        gx = static_cast<long>(std::floor(p.x / grid));
        gy = static_cast<long>(std::floor(p.y / grid));
      }
      for (std::size_t h = detail::cell_hash(gx, gy) & (cap - 1);; h = (h + 1) & (cap - 1)) {
        if (ws.slot_stamp[h] != ws.stamp) {
          ws.slot_stamp[h] = ws.stamp;
          ws.slot_key[h] = {gx, gy};
          ws.cells.emplace_back(gx, gy);
          break;
        }
        if (ws.slot_key[h] == std::make_pair(gx, gy)) break;
      }
    }
  }
  // Dense buckets of side >= 1.0001 r (grown if the extent would need too many), so every
  // neighbour within r of a centre is in the 3x3 buckets around it; CSR by counting sort, which
  // keeps P_f order within a bucket.
  double min_x = pf[0].x;
  double max_x = pf[0].x;
  double min_y = pf[0].y;
  double max_y = pf[0].y;
  for (const auto& p : pf) {
    min_x = std::min(min_x, p.x);
    max_x = std::max(max_x, p.x);
    min_y = std::min(min_y, p.y);
    max_y = std::max(max_y, p.y);
  }
  constexpr double max_buckets = 1 << 20;
  double bucket = r * 1.0001;
  const double span_x = max_x - min_x + bucket;
  const double span_y = max_y - min_y + bucket;
  if (span_x / bucket * (span_y / bucket) > max_buckets)
    bucket = std::sqrt(span_x * span_y / max_buckets) * 1.01;
  const auto bx0 = static_cast<long>(std::floor(min_x / bucket));
  const auto by0 = static_cast<long>(std::floor(min_y / bucket));
  const auto nbx =
      static_cast<std::size_t>(static_cast<long>(std::floor(max_x / bucket)) - bx0 + 1);
  const auto nby =
      static_cast<std::size_t>(static_cast<long>(std::floor(max_y / bucket)) - by0 + 1);
  const auto bucket_x = [&](double x) { return static_cast<long>(std::floor(x / bucket)) - bx0; };
  const auto bucket_y = [&](double y) { return static_cast<long>(std::floor(y / bucket)) - by0; };
  ws.start.assign(nbx * nby + 1, 0U);
  ws.bucket_of.resize(np);
  for (std::size_t i = 0; i < np; ++i) {
    const auto b = static_cast<std::uint32_t>(static_cast<std::size_t>(bucket_x(pf[i].x)) * nby +
                                              static_cast<std::size_t>(bucket_y(pf[i].y)));
    ws.bucket_of[i] = b;
    ++ws.start[b + 1];
  }
  for (std::size_t b = 1; b < ws.start.size(); ++b) ws.start[b] += ws.start[b - 1];
  ws.order.resize(np);
  {
    // start[b] serves as the fill cursor of bucket b, then is shifted back.
    for (std::size_t i = 0; i < np; ++i)
      ws.order[ws.start[ws.bucket_of[i]]++] = static_cast<std::uint32_t>(i);
    for (std::size_t b = ws.start.size() - 1; b > 0; --b) ws.start[b] = ws.start[b - 1];
    ws.start[0] = 0;
  }
  auto& members = ws.members;
  const std::size_t first_out = out.size();
  // The paper's test hypot(dx, dy) < r, settled by the squared distance unless it is within
  // 1e-12 of r^2 (d^2 carries < 3 ulp, hypot < 1 ulp): the same answers, hypot only in a
  // near-tie (or a NaN). hypot was a quarter of the paper row's instructions.
  const bool screen = r > 1e-100 && r < 1e100;
  const double inside_below = screen ? r * r * (1.0 - 1e-12) : -1.0;
  const double outside_above = screen ? r * r * (1.0 + 1e-12) : -1.0;
  const auto within_r = [&](double dx, double dy) {
    const double d2 = dx * dx + dy * dy;
    if (screen && d2 < inside_below) return true;
    if (screen && d2 > outside_above) return false;
    return std::hypot(dx, dy) < r;
  };
  for (const auto& [gx, gy] : ws.cells) {
    double cx = 0.0;
    double cy = 0.0;
    if (coded) {
      cx = static_cast<double>(static_cast<float>(gx) * as_coded_grid_m + as_coded_grid_m / 2);
      cy = static_cast<double>(static_cast<float>(gy) * as_coded_grid_m + as_coded_grid_m / 2);
    } else {
      cx = (static_cast<double>(gx) + 0.5) * grid;
      cy = (static_cast<double>(gy) + 0.5) * grid;
    }
    // 3. neighbours within r, in P_f order (the authors' brute-force order).
    members.clear();
    const long bx = bucket_x(cx);
    const long by = bucket_y(cy);
    const long y_lo = std::max(by - 1, 0L);
    const long y_hi = std::min(by + 1, static_cast<long>(nby) - 1);
    const float fcx = static_cast<float>(cx);
    const float fcy = static_cast<float>(cy);
    for (long ix = std::max(bx - 1, 0L);
         ix <= std::min(bx + 1, static_cast<long>(nbx) - 1) && y_lo <= y_hi; ++ix) {
      const std::size_t row0 = static_cast<std::size_t>(ix) * nby;
      const std::uint32_t o_end = ws.start[row0 + static_cast<std::size_t>(y_hi) + 1];
      for (std::uint32_t o = ws.start[row0 + static_cast<std::size_t>(y_lo)]; o < o_end; ++o) {
        const std::uint32_t m = ws.order[o];
        const auto& p = pf[m];
        bool inside = false;
        if (coded) {
          const float dx = fcx - static_cast<float>(p.x);
          const float dy = fcy - static_cast<float>(p.y);
          inside = static_cast<double>(std::sqrt(dx * dx + dy * dy)) < r;
        } else {
          inside = within_r(cx - p.x, cy - p.y);
        }
        if (inside) members.push_back(m);
      }
    }
    if (members.size() < min_points) continue;
    std::sort(members.begin(), members.end());
    const auto n = static_cast<int>(members.size());
    double mx = 0.0;
    double my = 0.0;
    Eigen::Matrix2d cov;
    double isum = 0.0;
    for (const auto m : members) isum += static_cast<double>(pf[m].intensity);
    if (coded) {  // float sums in P_f order, as in the code
      float sx = 0.0F;
      float sy = 0.0F;
      for (const auto m : members) {
        sx += static_cast<float>(pf[m].x);
        sy += static_cast<float>(pf[m].y);
      }
      sx /= static_cast<float>(n);
      sy /= static_cast<float>(n);
      float sxx = 0.0F;
      float syy = 0.0F;
      float sxy = 0.0F;
      for (const auto m : members) {
        const float dx = static_cast<float>(pf[m].x) - sx;
        const float dy = static_cast<float>(pf[m].y) - sy;
        sxx += dx * dx;
        syy += dy * dy;
        sxy += dx * dy;
      }
      const auto nm1 = static_cast<float>(n - 1);
      cov << static_cast<double>(sxx / nm1), static_cast<double>(sxy / nm1),
          static_cast<double>(sxy / nm1), static_cast<double>(syy / nm1);
      mx = static_cast<double>(sx);
      my = static_cast<double>(sy);
    } else {
      for (const auto m : members) {
        mx += pf[m].x;
        my += pf[m].y;
      }
      mx /= n;
      my /= n;
      double sxx = 0.0;
      double syy = 0.0;
      double sxy = 0.0;
      for (const auto m : members) {
        sxx += (pf[m].x - mx) * (pf[m].x - mx);
        syy += (pf[m].y - my) * (pf[m].y - my);
        sxy += (pf[m].x - mx) * (pf[m].y - my);
      }
      cov << sxx / (n - 1), sxy / (n - 1), sxy / (n - 1), syy / (n - 1);
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(cov, Eigen::EigenvaluesOnly);
    const Eigen::Vector2d ev = solver.eigenvalues();
    if (coded) {
      const auto emax = static_cast<float>(ev.maxCoeff());
      const auto emin = static_cast<float>(ev.minCoeff());
      if (static_cast<double>(emax / emin) > max_condition) continue;
    } else {
      if (!(ev.minCoeff() > 0.0) || ev.maxCoeff() / ev.minCoeff() > max_condition) continue;
      const auto az0 = pf[members.front()].azimuth;
      const bool one_azimuth = std::all_of(members.begin(), members.end(),
                                           [&](std::uint32_t m) { return pf[m].azimuth == az0; });
      if (one_azimuth) continue;
    }
    // 4. the mean as the point.
    double dist = 0.0;
    double theta = 0.0;
    if (coded) {
      const auto fx = static_cast<float>(mx);
      const auto fy = static_cast<float>(my);
      dist = static_cast<double>(std::sqrt(fx * fx + fy * fy));
      theta = std::atan2(static_cast<double>(fy), static_cast<double>(fx));
    } else {
      dist = std::hypot(mx, my);
      theta = std::atan2(my, mx);
    }
    double angle = std::fmod(theta, 2 * std::numbers::pi);
    if (angle < 0) angle += 2 * std::numbers::pi;
    const auto [time, index] = interpolate_time(scan, angle);
    out.push_back(make_point(dist, angle, time, static_cast<std::uint32_t>(index),
                             static_cast<float>(isum / n)));
  }
  std::sort(out.points.begin() + static_cast<std::ptrdiff_t>(first_out), out.points.end(),
            [](const radar_point& x, const radar_point& y) {
              return x.azimuth_index != y.azimuth_index ? x.azimuth_index < y.azimuth_index
                                                        : x.range_m < y.range_m;
            });
}

static_assert(Extractor<cfear, std::uint8_t> && Extractor<cfear, float>);

}  // namespace radar_extract::extractors
