// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <system_error>
#include <vector>

#include <radar_extract/error.hpp>
#include <radar_extract/io/detail/png_codec.hpp>
#include <radar_extract/polar_scan.hpp>

namespace radar_extract::io {

/// Metadata bytes at the start of every Navtech PNG row: int64 LE timestamp (us),
/// uint16 LE encoder count, one flag byte.
inline constexpr std::size_t navtech_metadata_bytes = 11;

/// Range bins per azimuth of the known layouts.
inline constexpr std::size_t oxford_bin_count = 3768;     ///< Oxford CTS350-X
inline constexpr std::size_t boreas_bin_count = 3360;     ///< Boreas CIR204
inline constexpr std::size_t boreas_rt_bin_count = 6848;  ///< Boreas-RT RAS6

/// Range resolutions (m per bin) of the known layouts.
inline constexpr double oxford_range_resolution = 0.0432;
inline constexpr double boreas_old_range_resolution = 0.0596;   ///< before the firmware upgrade
inline constexpr double boreas_new_range_resolution = 0.04381;  ///< after the firmware upgrade
/// Boreas-RT (RAS6) frames carry the new firmware's resolution (data README, sensor configs).
inline constexpr double boreas_rt_range_resolution = boreas_new_range_resolution;
/// Boreas range offset (Navtech-provided, metres added to `bin * resolution`).
inline constexpr double boreas_range_offset = -0.31;
/// Boreas radar firmware upgrade: scans stamped at or after this (Unix microseconds) use
/// the new resolution (2021-09-21, pyboreas `radar_resolution_upgrade_time`).
inline constexpr std::int64_t boreas_resolution_upgrade_us = 1632182400LL * 1000000LL;

/// The Boreas CIR204 resolution of a scan stamped at `timestamp_us`.
[[nodiscard]] constexpr double boreas_range_resolution(std::int64_t timestamp_us) noexcept {
  return timestamp_us < boreas_resolution_upgrade_us ? boreas_old_range_resolution
                                                     : boreas_new_range_resolution;
}

/// Range of a bin a reader infers from a Navtech layout (no file stores it).
struct navtech_layout_range {
  double range_resolution = 0.0;  ///< metres per bin
  double range_offset = 0.0;      ///< metres added to `bin * range_resolution`
};

/// @brief The one rule every Navtech reader uses: 3768 bins = Oxford (0.0432 m, offset 0);
/// 3360 bins = Boreas (resolution from `timestamp_us`, see boreas_range_resolution; offset
/// -0.31 m); 6848 bins = Boreas-RT (0.04381 m, offset -0.31 m); nothing for other counts.
[[nodiscard]] constexpr std::optional<navtech_layout_range> navtech_layout_range_of(
    std::size_t bins, std::int64_t timestamp_us) noexcept {
  if (bins == oxford_bin_count) return navtech_layout_range{oxford_range_resolution, 0.0};
  if (bins == boreas_bin_count)
    return navtech_layout_range{boreas_range_resolution(timestamp_us), boreas_range_offset};
  if (bins == boreas_rt_bin_count)
    return navtech_layout_range{boreas_rt_range_resolution, boreas_range_offset};
  return std::nullopt;
}

/// Options of the Navtech PNG reader. Unset resolution/offset come from the layout
/// (navtech_layout_range_of); any other bin count needs an explicit `range_resolution`
/// (offset then defaults to 0).
struct navtech_png_options {
  std::optional<double> range_resolution;             ///< metres per bin override
  std::optional<double> range_offset;                 ///< metres offset override
  std::uint32_t encoder_size = navtech_encoder_size;  ///< encoder counts per revolution
};

namespace detail {

/// Parses a file stem that is a whole decimal integer (Navtech file names are timestamps).
[[nodiscard]] inline std::optional<std::int64_t> integer_stem(const std::string& stem) {
  if (stem.empty()) return std::nullopt;
  std::int64_t value = 0;
  const char* first = stem.data();
  const char* last = first + stem.size();
  const auto [ptr, ec] = std::from_chars(first, last, value);
  if (ec != std::errc{} || ptr != last) return std::nullopt;
  return value;
}

inline std::int64_t load_le_i64(const std::uint8_t* p) noexcept {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8U) | p[i];
  return static_cast<std::int64_t>(v);
}

inline void store_le_i64(std::uint8_t* p, std::int64_t value) noexcept {
  auto v = static_cast<std::uint64_t>(value);
  for (int i = 0; i < 8; ++i) {
    p[i] = static_cast<std::uint8_t>(v & 0xffU);
    v >>= 8U;
  }
}

}  // namespace detail

/// @brief Decodes a Navtech polar PNG (Oxford / Boreas / Boreas-RT layout) from memory.
/// `name` is the file name: used in error messages and, when its stem is an integer, as
/// the scan timestamp (else row 0's timestamp is used).
/// @throws input_error naming `name` and the reason for any malformed input.
[[nodiscard]] inline polar_scan<std::uint8_t> read_navtech_png_memory(
    std::span<const std::byte> bytes, const std::string& name,
    const navtech_png_options& options = {}) {
  if (options.encoder_size == 0 || options.encoder_size > 65536U)
    throw input_error(name, "encoder_size option must be in 1..65536");
  if (options.range_resolution &&
      !(*options.range_resolution > 0.0 && std::isfinite(*options.range_resolution)))
    throw input_error(name, "range_resolution option must be a positive finite number");
  if (options.range_offset && !std::isfinite(*options.range_offset))
    throw input_error(name, "range_offset option must be finite");

  // One buffer for the whole decoded image; rows are copied out once.
  std::vector<std::uint8_t> pixels;
  const auto header = detail::decode_png(
      bytes, name,
      [&](const detail::png_header& h) {
        if (h.color_type == PNG_COLOR_TYPE_GRAY_ALPHA)
          throw input_error(name,
                            "grey+alpha PNG (colour type 4); Navtech scans are 8-bit "
                            "greyscale without alpha");
        if (h.color_type != PNG_COLOR_TYPE_GRAY)
          throw input_error(name, "colour PNG (colour type " + std::to_string(h.color_type) +
                                      "); Navtech scans are 8-bit greyscale");
        if (h.bit_depth != 8)
          throw input_error(
              name, std::to_string(h.bit_depth) + "-bit PNG; Navtech scans are 8-bit greyscale");
        if (h.width <= navtech_metadata_bytes)
          throw input_error(name, "image is " + std::to_string(h.width) +
                                      " columns wide; a Navtech scan needs more than 11 (11 "
                                      "metadata bytes, then range bins)");
      },
      pixels);

  const std::size_t width = header.width;
  const std::size_t rows = header.height;
  const std::size_t bins = width - navtech_metadata_bytes;
  const std::uint8_t* const px = pixels.data();

  std::int64_t scan_time = detail::load_le_i64(px);
  if (const auto stem = detail::integer_stem(std::filesystem::path(name).stem().string())) {
    scan_time = *stem;
  }

  double resolution = 0.0;
  double offset = 0.0;
  if (const auto layout = navtech_layout_range_of(bins, scan_time)) {
    resolution = layout->range_resolution;
    offset = layout->range_offset;
  } else if (!options.range_resolution) {
    throw input_error(name, "unknown Navtech layout with " + std::to_string(bins) +
                                " range bins (known: 3768 Oxford, 3360 Boreas, 6848 Boreas-RT; a "
                                "RADIATE scan is read with read_radiate_png / radiate:DIR); "
                                "pass an explicit range_resolution");
  }
  if (options.range_resolution) resolution = *options.range_resolution;
  if (options.range_offset) offset = *options.range_offset;

  polar_scan<std::uint8_t> scan(rows, bins, resolution, offset, options.encoder_size);
  scan.set_timestamp_us(scan_time);
  auto times = scan.timestamps_us();
  auto flags = scan.flags();
  auto samples = scan.samples();
  for (std::size_t a = 0; a < rows; ++a) {
    const std::uint8_t* row = px + a * width;
    times[a] = detail::load_le_i64(row);
    if (a > 0 && times[a] < times[a - 1]) {
      throw input_error(name, "timestamps go backwards at azimuth " + std::to_string(a) + " (" +
                                  std::to_string(times[a]) + " < " + std::to_string(times[a - 1]) +
                                  ")");
    }
    const auto encoder = static_cast<std::uint16_t>(row[8] | (row[9] << 8U));
    if (encoder >= options.encoder_size) {
      throw input_error(name, "encoder value " + std::to_string(encoder) + " at azimuth " +
                                  std::to_string(a) + " is beyond the encoder size " +
                                  std::to_string(options.encoder_size));
    }
    scan.set_encoder(a, encoder);
    flags[a] = row[10];
    std::memcpy(samples.data() + a * bins, row + navtech_metadata_bytes, bins);
  }
  return scan;
}

/// @brief Reads a Navtech polar PNG file (see read_navtech_png_memory).
[[nodiscard]] inline polar_scan<std::uint8_t> read_navtech_png(
    const std::filesystem::path& path, const navtech_png_options& options = {}) {
  const auto bytes = detail::read_file_bytes(path);
  return read_navtech_png_memory(bytes, path.string(), options);
}

/// @brief Encodes a scan in the Navtech PNG layout (11 metadata bytes then the bins per
/// row). The range resolution and offset are not stored in the file: the reader infers
/// them from the bin count (or takes them as options).
[[nodiscard]] inline std::vector<std::byte> write_navtech_png_memory(
    const polar_scan_view<std::uint8_t>& scan, const std::string& name = "navtech png") {
  if (scan.empty()) throw input_error(name, "cannot write an empty scan");
  if (scan.samples.size() != scan.azimuth_count * scan.bin_count)
    throw input_error(name, "sample count does not match azimuths x bins");
  if (scan.timestamps_us.size() != scan.azimuth_count ||
      scan.encoders.size() != scan.azimuth_count || scan.flags.size() != scan.azimuth_count)
    throw input_error(name, "per-azimuth timestamps, encoders and flags must all be given");
  const std::size_t width = scan.bin_count + navtech_metadata_bytes;
  if (width > 0x7fffffffU || scan.azimuth_count > 0x7fffffffU)
    throw input_error(name, "scan too large for PNG");
  std::vector<std::uint8_t> pixels(width * scan.azimuth_count);
  for (std::size_t a = 0; a < scan.azimuth_count; ++a) {
    std::uint8_t* row = pixels.data() + a * width;
    detail::store_le_i64(row, scan.timestamps_us[a]);
    row[8] = static_cast<std::uint8_t>(scan.encoders[a] & 0xffU);
    row[9] = static_cast<std::uint8_t>(scan.encoders[a] >> 8U);
    row[10] = scan.flags[a];
    std::memcpy(row + navtech_metadata_bytes, scan.samples.data() + a * scan.bin_count,
                scan.bin_count);
  }
  return detail::encode_png(static_cast<std::uint32_t>(width),
                            static_cast<std::uint32_t>(scan.azimuth_count), 1, pixels.data(), name);
}

/// @brief Writes a scan as a Navtech polar PNG. Name the file `<timestamp_us>.png` to
/// keep the scan timestamp; read back with the same resolution/offset (inferred for the
/// known layouts, else as options) the scan compares equal.
inline void write_navtech_png(const std::filesystem::path& path,
                              const polar_scan_view<std::uint8_t>& scan) {
  const auto bytes = write_navtech_png_memory(scan, path.string());
  detail::write_file_bytes(path, bytes);
}

}  // namespace radar_extract::io
