// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <string>
#include <type_traits>
#include <vector>

#include <radar_extract/error.hpp>
#include <radar_extract/io/png_image.hpp>
#include <radar_extract/point_cloud.hpp>
#include <radar_extract/polar_scan.hpp>

namespace radar_extract::io {

/// How polar samples are looked up for a Cartesian pixel.
enum class polar_interpolation : std::uint8_t {
  nearest,   ///< nearest azimuth row, nearest bin
  bilinear,  ///< linear in azimuth (between the two neighbouring encoder angles) and in range
};

/// @brief Linear contrast stretch then gamma: `out = clamp((v - black)/(white - black))^gamma`.
/// Values are on the byte scale (0..255), whatever the scan's sample type.
struct render_contrast {
  double black_level = 0.0;    ///< sample value shown black
  double white_level = 255.0;  ///< sample value shown white
  double gamma = 1.0;          ///< < 1 brightens faint returns
};

/// @brief Geometry and look of a Cartesian rendering.
/// The image is centred on the sensor, forward (+x) up and +y to the right: seen from
/// above for the z-down Boreas/Oxford radar frame (azimuth clockwise). It covers
/// [-extent, extent] metres in both directions.
struct cartesian_render_options {
  double metres_per_pixel = 0.25;
  double extent_m = 75.0;
  polar_interpolation interpolation = polar_interpolation::bilinear;
  render_contrast contrast{};
  /// false: sample j sits at range `j*res + offset` (the library and extractor convention,
  /// so drawn points land on their returns). true: at `(j+0.5)*res + offset`, the
  /// bin-centre convention of the Oxford SDK / pyboreas image warping.
  bool half_bin_centre = false;
};

/// An RGB colour.
struct rgb_colour {
  std::uint8_t r = 0;
  std::uint8_t g = 0;
  std::uint8_t b = 0;
};

/// Marker shapes for drawn points.
enum class marker_shape : std::uint8_t { disc, cross, square };

/// @brief How `draw_point_cloud` marks each point.
struct point_style {
  rgb_colour colour{255, 40, 40};
  marker_shape shape = marker_shape::disc;
  int radius_px = 1;  ///< 0 draws single pixels
};

/// A distinct colour per index for drawing several clouds over one scan.
[[nodiscard]] inline rgb_colour palette_colour(std::size_t index) noexcept {
  constexpr std::array<rgb_colour, 6> colours{
      {{255, 40, 40}, {40, 220, 60}, {60, 140, 255}, {255, 200, 0}, {230, 60, 230}, {0, 230, 230}}};
  return colours[index % colours.size()];
}

namespace detail {

/// Image side length in pixels for the options, validated.
inline std::size_t render_side(const cartesian_render_options& o) {
  if (!(o.metres_per_pixel > 0.0) || !std::isfinite(o.metres_per_pixel))
    throw input_error("metres_per_pixel", "must be a positive finite number");
  if (!(o.extent_m > 0.0) || !std::isfinite(o.extent_m))
    throw input_error("extent_m", "must be a positive finite number");
  const double side = std::round(2.0 * o.extent_m / o.metres_per_pixel);
  if (side < 1.0 || side > 16384.0)
    throw input_error("extent_m / metres_per_pixel",
                      "gives an image side of " + std::to_string(side) + " pixels (1..16384)");
  return static_cast<std::size_t>(side);
}

/// Azimuth rows sorted by angle in [0, 2pi), for looking up a pixel's neighbours.
struct azimuth_table {
  std::vector<double> angle;     // sorted
  std::vector<std::size_t> row;  // polar row of each sorted angle
};

template <class Sample>
azimuth_table make_azimuth_table(const polar_scan_view<Sample>& scan) {
  constexpr double two_pi = 2.0 * std::numbers::pi;
  std::vector<std::size_t> order(scan.azimuth_count);
  std::vector<double> wrapped(scan.azimuth_count);
  for (std::size_t a = 0; a < scan.azimuth_count; ++a) {
    order[a] = a;
    double phi = std::fmod(scan.azimuths_rad[a], two_pi);
    if (phi < 0.0) phi += two_pi;
    wrapped[a] = phi;
  }
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t l, std::size_t r) { return wrapped[l] < wrapped[r]; });
  azimuth_table t;
  t.angle.reserve(order.size());
  t.row.reserve(order.size());
  for (const std::size_t a : order) {
    t.angle.push_back(wrapped[a]);
    t.row.push_back(a);
  }
  return t;
}

}  // namespace detail

/// @brief Pixel centre (column, row) of a point in the sensor frame, for the options'
/// geometry (fractional; pixel (c, r) covers [c-0.5, c+0.5]).
[[nodiscard]] inline std::array<double, 2> metres_to_pixel(const cartesian_render_options& o,
                                                           double x_m, double y_m) {
  const auto side = static_cast<double>(detail::render_side(o));
  return {y_m / o.metres_per_pixel + side / 2.0 - 0.5, side / 2.0 - x_m / o.metres_per_pixel - 0.5};
}

/// @brief Renders a polar scan to a Cartesian RGB image (grey levels), looking up every
/// pixel centre in polar coordinates with each row's own encoder azimuth.
/// Pixels beyond the last bin or before range 0 are black.
template <ScanSample Sample>
[[nodiscard]] image render_cartesian(const polar_scan_view<Sample>& scan,
                                     const cartesian_render_options& options = {}) {
  const std::size_t side = detail::render_side(options);
  if (scan.empty()) throw input_error("render_cartesian", "empty scan");
  if (scan.samples.size() != scan.azimuth_count * scan.bin_count ||
      scan.azimuths_rad.size() != scan.azimuth_count)
    throw input_error("render_cartesian", "scan sizes are inconsistent");
  if (!(scan.range_resolution > 0.0)) throw input_error("render_cartesian", "range resolution");
  const auto& c = options.contrast;
  if (!(c.white_level > c.black_level) || !(c.gamma > 0.0) || !std::isfinite(c.gamma))
    throw input_error("contrast", "needs white_level > black_level and gamma > 0");

  // Tone curve as a 256-entry table for bytes; floats go through the same function.
  const auto tone = [&](double v) {
    double u = (v - c.black_level) / (c.white_level - c.black_level);
    u = std::clamp(u, 0.0, 1.0);
    if (c.gamma != 1.0) u = std::pow(u, c.gamma);
    return static_cast<std::uint8_t>(std::lround(u * 255.0));
  };
  std::array<std::uint8_t, 256> tone_table{};
  for (std::size_t v = 0; v < 256; ++v) tone_table[v] = tone(static_cast<double>(v));

  const auto table = detail::make_azimuth_table(scan);
  const std::size_t n = table.angle.size();
  constexpr double two_pi = 2.0 * std::numbers::pi;
  const double shift = options.half_bin_centre ? 0.5 : 0.0;
  const double last_bin = static_cast<double>(scan.bin_count - 1);

  image img(side, side, pixel_format::rgb8);
  const double half = static_cast<double>(side) / 2.0;
  for (std::size_t pr = 0; pr < side; ++pr) {
    const double x = (half - (static_cast<double>(pr) + 0.5)) * options.metres_per_pixel;
    std::uint8_t* out = img.row(pr).data();
    for (std::size_t pc = 0; pc < side; ++pc, out += 3) {
      const double y = ((static_cast<double>(pc) + 0.5) - half) * options.metres_per_pixel;
      const double bin = (std::hypot(x, y) - scan.range_offset) / scan.range_resolution - shift;
      double value = 0.0;
      if (bin >= -0.5 && bin <= last_bin + 0.5) {
        double phi = std::atan2(y, x);
        if (phi < 0.0) phi += two_pi;
        // Neighbours: the last sorted angle <= phi (wrapping) and the next one.
        const auto it = std::upper_bound(table.angle.begin(), table.angle.end(), phi);
        const std::size_t hi =
            it == table.angle.end() ? 0 : static_cast<std::size_t>(it - table.angle.begin());
        const std::size_t lo = hi == 0 ? n - 1 : hi - 1;
        double a_lo = table.angle[lo];
        double a_hi = table.angle[hi];
        if (a_lo > phi) a_lo -= two_pi;
        if (a_hi < phi) a_hi += two_pi;
        if (n == 1) a_hi = a_lo + two_pi;
        const double gap = a_hi - a_lo;
        const double w_az = gap > 0.0 ? (phi - a_lo) / gap : 0.0;
        const auto sample_at = [&](std::size_t row, std::size_t b) {
          return static_cast<double>(scan.samples[row * scan.bin_count + b]);
        };
        if (options.interpolation == polar_interpolation::nearest) {
          const std::size_t row = w_az < 0.5 ? table.row[lo] : table.row[hi];
          const auto b = static_cast<std::size_t>(std::clamp(std::round(bin), 0.0, last_bin));
          value = sample_at(row, b);
        } else {
          const double bc = std::clamp(bin, 0.0, last_bin);
          const auto b0 = static_cast<std::size_t>(bc);
          const std::size_t b1 = std::min(b0 + 1, scan.bin_count - 1);
          const double wb = bc - static_cast<double>(b0);
          const auto along = [&](std::size_t row) {
            return (1.0 - wb) * sample_at(row, b0) + wb * sample_at(row, b1);
          };
          value = (1.0 - w_az) * along(table.row[lo]) + w_az * along(table.row[hi]);
        }
      }
      std::uint8_t g = 0;
      if constexpr (std::is_same_v<Sample, std::uint8_t>) {
        g = options.interpolation == polar_interpolation::nearest
                ? tone_table[static_cast<std::size_t>(value)]
                : tone(value);
      } else {
        g = tone(value);
      }
      out[0] = g;
      out[1] = g;
      out[2] = g;
    }
  }
  return img;
}

/// @brief Draws every point of `cloud` (its x_m, y_m) over an image made by
/// render_cartesian with the same `options`. Points outside the image are skipped.
inline void draw_point_cloud(image& img, const point_cloud& cloud,
                             const cartesian_render_options& options,
                             const point_style& style = {}) {
  if (img.format != pixel_format::rgb8) throw input_error("draw_point_cloud", "needs an RGB image");
  const std::size_t side = detail::render_side(options);
  if (img.width != side || img.height != side)
    throw input_error("draw_point_cloud", "image size does not match the render options");
  const int r = std::max(0, style.radius_px);
  const auto w = static_cast<long>(img.width);
  const auto h = static_cast<long>(img.height);
  const auto put = [&](long px, long py) {
    if (px < 0 || py < 0 || px >= w || py >= h) return;
    std::uint8_t* p = img.pixel(static_cast<std::size_t>(px), static_cast<std::size_t>(py));
    p[0] = style.colour.r;
    p[1] = style.colour.g;
    p[2] = style.colour.b;
  };
  for (const auto& point : cloud) {
    if (!std::isfinite(point.x_m) || !std::isfinite(point.y_m)) continue;
    const auto [fc, fr] = metres_to_pixel(options, point.x_m, point.y_m);
    if (fc < -r - 1.0 || fr < -r - 1.0 || fc > static_cast<double>(w + r) ||
        fr > static_cast<double>(h + r))
      continue;
    const long cx = std::lround(fc);
    const long cy = std::lround(fr);
    for (long dy = -r; dy <= r; ++dy) {
      for (long dx = -r; dx <= r; ++dx) {
        const bool on = style.shape == marker_shape::square ||
                        (style.shape == marker_shape::disc && dx * dx + dy * dy <= r * r) ||
                        (style.shape == marker_shape::cross && (dx == 0 || dy == 0));
        if (on) put(cx + dx, cy + dy);
      }
    }
  }
}

/// @brief Contrast from the scan's own histogram: black at the `low` quantile and white
/// at the `high` quantile of all samples (e.g. 0.5 and 0.999 show the returns above the
/// noise floor).
template <ScanSample Sample>
[[nodiscard]] render_contrast auto_contrast(const polar_scan_view<Sample>& scan, double low = 0.5,
                                            double high = 0.999, double gamma = 1.0) {
  if (!(low >= 0.0 && low < high && high <= 1.0))
    throw input_error("auto_contrast", "needs 0 <= low < high <= 1");
  if (scan.samples.empty()) throw input_error("auto_contrast", "empty scan");
  std::array<std::size_t, 256> hist{};
  for (const Sample s : scan.samples) {
    const double v = std::clamp(static_cast<double>(s), 0.0, 255.0);
    ++hist[static_cast<std::size_t>(v)];
  }
  const auto total = static_cast<double>(scan.samples.size());
  const auto quantile = [&](double q) {
    double cumulative = 0.0;
    for (std::size_t v = 0; v < 256; ++v) {
      cumulative += static_cast<double>(hist[v]);
      if (cumulative >= q * total) return static_cast<double>(v);
    }
    return 255.0;
  };
  render_contrast c;
  c.black_level = quantile(low);
  c.white_level = std::max(quantile(high), c.black_level + 1.0);
  c.gamma = gamma;
  return c;
}

}  // namespace radar_extract::io
