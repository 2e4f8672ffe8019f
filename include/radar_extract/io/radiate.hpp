// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <istream>
#include <numbers>
#include <ostream>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <radar_extract/error.hpp>
#include <radar_extract/io/detail/png_codec.hpp>
#include <radar_extract/io/detail/text_fields.hpp>
#include <radar_extract/polar_scan.hpp>

namespace radar_extract::io {

/// RADIATE Navtech CTS350-X range resolution: 576 bins cover 100 m, 0.173611 m per bin (as
/// the RADIATE data README states; 0.175 would put the last bin at 100.8 m).
inline constexpr double radiate_range_resolution = 100.0 / 576.0;

/// @brief Options of the RADIATE polar reader. The files carry no metadata, so these
/// describe the sensor.
struct radiate_options {
  double range_resolution = radiate_range_resolution;  ///< metres per bin
  double range_offset = 0.0;                           ///< metres
  /// Time one sweep takes; azimuth i is stamped `frame_time + i * sweep / N`
  /// (frame time = azimuth 0). 0 gives every azimuth the frame time.
  std::int64_t sweep_duration_us = 250000;
  std::uint32_t encoder_size = navtech_encoder_size;  ///< stored encoder counts per revolution
};

/// One line of RADIATE's `Navtech_Polar.txt`: `Frame: 000001 Time: 1574859771.744660272`.
struct radiate_frame_time {
  std::int64_t frame = 0;         ///< frame number (the PNG is `Navtech_Polar/%06d.png`)
  std::int64_t timestamp_us = 0;  ///< seconds converted exactly, truncated to microseconds

  friend bool operator==(const radiate_frame_time&, const radiate_frame_time&) = default;
};

/// @brief Reads `Navtech_Polar.txt` from a stream. @throws input_error naming `name`, the
/// line and the field for malformed lines.
[[nodiscard]] inline std::vector<radiate_frame_time> read_radiate_timestamps(
    std::istream& in, const std::string& name) {
  detail::line_reader lines(in, name);
  std::string line;
  std::vector<std::string_view> fields;
  std::vector<radiate_frame_time> out;
  while (lines.next(line)) {
    if (detail::is_blank(line)) continue;
    detail::split_whitespace(line, fields);
    const std::string where = lines.where();
    detail::expect_fields(fields.size(), 4, where);
    if (fields[0] != "Frame:" || fields[2] != "Time:")
      throw input_error(where, "expected 'Frame: <n> Time: <seconds>'");
    radiate_frame_time f;
    f.frame = detail::parse_int64(fields[1], where, "Frame");
    f.timestamp_us = detail::parse_seconds_to_us(fields[3], where, "Time");
    out.push_back(f);
  }
  return out;
}

/// Reads a RADIATE `Navtech_Polar.txt` file.
[[nodiscard]] inline std::vector<radiate_frame_time> read_radiate_timestamps(
    const std::filesystem::path& path) {
  auto in = detail::open_text(path);
  return read_radiate_timestamps(in, path.string());
}

/// Writes `Navtech_Polar.txt` lines (times with 6 decimals).
inline void write_radiate_timestamps(std::ostream& out,
                                     std::span<const radiate_frame_time> frames) {
  for (const auto& f : frames) {
    char frame[32];
    std::snprintf(frame, sizeof frame, "%06lld", static_cast<long long>(f.frame));
    const auto t = f.timestamp_us;
    const auto magnitude =
        t < 0 ? 0 - static_cast<std::uint64_t>(t) : static_cast<std::uint64_t>(t);
    std::string frac = std::to_string(magnitude % 1'000'000U);
    frac.insert(0, 6 - frac.size(), '0');
    out << "Frame: " << frame << " Time: " << (t < 0 ? "-" : "") << magnitude / 1'000'000U << '.'
        << frac << '\n';
  }
}

/// The polar PNG of a frame inside a RADIATE sequence folder.
[[nodiscard]] inline std::filesystem::path radiate_frame_path(const std::filesystem::path& folder,
                                                              std::int64_t frame) {
  char file[32];
  std::snprintf(file, sizeof file, "%06lld.png", static_cast<long long>(frame));
  return folder / "Navtech_Polar" / file;
}

/// @brief Decodes a RADIATE polar PNG (transposed: one column per azimuth, one row per
/// range bin, no metadata) into a scan with evenly spaced azimuths, the same type as the
/// Navtech reader returns. 8-bit grey, or RGB whose three channels are equal.
[[nodiscard]] inline polar_scan<std::uint8_t> read_radiate_png_memory(
    std::span<const std::byte> bytes, const std::string& name, std::int64_t frame_time_us,
    const radiate_options& options = {}) {
  if (!(options.range_resolution > 0.0) || !std::isfinite(options.range_resolution))
    throw input_error(name, "range_resolution option must be a positive finite number");
  if (!std::isfinite(options.range_offset))
    throw input_error(name, "range_offset option must be finite");
  if (options.sweep_duration_us < 0)
    throw input_error(name, "sweep_duration_us option must not be negative");
  if (options.encoder_size == 0 || options.encoder_size > 65536U)
    throw input_error(name, "encoder_size option must be in 1..65536");
  std::vector<std::uint8_t> pixels;
  const auto header = detail::decode_png(
      bytes, name,
      [&](const detail::png_header& h) {
        if (h.bit_depth != 8)
          throw input_error(
              name, std::to_string(h.bit_depth) + "-bit PNG; RADIATE polar scans are 8-bit");
        if (h.color_type != PNG_COLOR_TYPE_GRAY && h.color_type != PNG_COLOR_TYPE_RGB)
          throw input_error(name, "unsupported PNG colour type " + std::to_string(h.color_type));
      },
      pixels);
  const std::size_t azimuths = header.width;
  const std::size_t bins = header.height;
  const std::size_t channels = header.color_type == PNG_COLOR_TYPE_RGB ? 3 : 1;
  polar_scan<std::uint8_t> scan(azimuths, bins, options.range_resolution, options.range_offset,
                                options.encoder_size);
  scan.set_timestamp_us(frame_time_us);
  auto samples = scan.samples();
  // Transpose row by row: contiguous reads, strided writes.
  for (std::size_t b = 0; b < bins; ++b) {
    const std::uint8_t* row = pixels.data() + b * azimuths * channels;
    for (std::size_t a = 0; a < azimuths; ++a) {
      const std::uint8_t* px = row + a * channels;
      if (channels == 3 && (px[0] != px[1] || px[0] != px[2])) {
        throw input_error(name, "colour image: pixel (" + std::to_string(a) + ", " +
                                    std::to_string(b) + ") has unequal channels");
      }
      samples[a * bins + b] = px[0];
    }
  }
  const auto n = static_cast<double>(azimuths);
  const auto sweep = static_cast<double>(options.sweep_duration_us);
  for (std::size_t a = 0; a < azimuths; ++a) {
    const auto i = static_cast<double>(a);
    scan.set_azimuth(a, i * 2.0 * std::numbers::pi / n);
    scan.timestamps_us()[a] = frame_time_us + static_cast<std::int64_t>(std::floor(i * sweep / n));
  }
  return scan;
}

/// Reads a RADIATE polar PNG file (see read_radiate_png_memory).
[[nodiscard]] inline polar_scan<std::uint8_t> read_radiate_png(
    const std::filesystem::path& path, std::int64_t frame_time_us,
    const radiate_options& options = {}) {
  const auto bytes = detail::read_file_bytes(path);
  return read_radiate_png_memory(bytes, path.string(), frame_time_us, options);
}

/// @brief Writes a scan in the RADIATE layout (grey, column = azimuth, row = bin). Only
/// the samples are stored; timestamps and angles come from the options on reading.
inline void write_radiate_png(const std::filesystem::path& path,
                              const polar_scan_view<std::uint8_t>& scan) {
  if (scan.empty() || scan.samples.size() != scan.azimuth_count * scan.bin_count)
    throw input_error(path.string(), "cannot write an empty or inconsistent scan");
  if (scan.azimuth_count > 0x7fffffffU || scan.bin_count > 0x7fffffffU)
    throw input_error(path.string(), "scan too large for PNG");
  std::vector<std::uint8_t> pixels(scan.azimuth_count * scan.bin_count);
  for (std::size_t a = 0; a < scan.azimuth_count; ++a)
    for (std::size_t b = 0; b < scan.bin_count; ++b)
      pixels[b * scan.azimuth_count + a] = scan.samples[a * scan.bin_count + b];
  const auto bytes = detail::encode_png(static_cast<std::uint32_t>(scan.azimuth_count),
                                        static_cast<std::uint32_t>(scan.bin_count), 1,
                                        pixels.data(), path.string());
  detail::write_file_bytes(path, bytes);
}

}  // namespace radar_extract::io
