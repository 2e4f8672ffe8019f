// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cassert>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include <radar_extract/error.hpp>

namespace radar_extract {

/// Samples a polar scan may hold: native 8-bit Navtech bytes, or float on the same byte scale.
template <class S>
concept ScanSample = std::is_same_v<S, std::uint8_t> || std::is_same_v<S, float>;

/// Navtech encoder counts per revolution (Oxford, Boreas).
inline constexpr std::uint32_t navtech_encoder_size = 5600;

/// Per-azimuth flag byte values (Oxford "valid"; Boreas-RT chirp direction).
inline constexpr std::uint8_t oxford_valid_flag = 255;

/// @brief Non-owning, cheap-to-copy view of a polar scan: azimuth-major samples
/// (`azimuth_count` rows of `bin_count` bins) plus per-azimuth metadata.
/// The range of bin j is `j * range_resolution + range_offset` metres.
template <ScanSample Sample>
struct polar_scan_view {
  std::span<const Sample> samples;              ///< azimuth-major, size azimuth_count*bin_count
  std::size_t azimuth_count = 0;                ///< rows
  std::size_t bin_count = 0;                    ///< range bins per row
  std::span<const std::int64_t> timestamps_us;  ///< per azimuth, microseconds
  std::span<const double> azimuths_rad;         ///< per azimuth, from the encoder
  std::span<const std::uint16_t> encoders;      ///< per azimuth raw encoder count
  std::span<const std::uint8_t> flags;          ///< per azimuth flag byte
  std::uint32_t encoder_size = navtech_encoder_size;
  double range_resolution = 0.0;  ///< metres per bin
  double range_offset = 0.0;      ///< metres added to every range
  std::int64_t timestamp_us = 0;  ///< the scan's own timestamp (file name)

  [[nodiscard]] bool empty() const noexcept { return azimuth_count == 0 || bin_count == 0; }

  /// The bins of azimuth `a`.
  [[nodiscard]] std::span<const Sample> row(std::size_t a) const noexcept {
    assert(a < azimuth_count);
    return samples.subspan(a * bin_count, bin_count);
  }
  /// Bins [first, last) of azimuth `a`, clamped to the row.
  [[nodiscard]] std::span<const Sample> row(std::size_t a, std::size_t first,
                                            std::size_t last) const noexcept {
    last = last < bin_count ? last : bin_count;
    first = first < last ? first : last;
    return row(a).subspan(first, last - first);
  }
  [[nodiscard]] Sample at(std::size_t a, std::size_t bin) const noexcept {
    assert(a < azimuth_count && bin < bin_count);
    return samples[a * bin_count + bin];
  }
  /// Range in metres of a (possibly fractional) bin index.
  [[nodiscard]] double range_of_bin(double bin) const noexcept {
    return bin * range_resolution + range_offset;
  }
  /// Fractional bin index of a range in metres.
  [[nodiscard]] double bin_of_range(double range_m) const noexcept {
    return (range_m - range_offset) / range_resolution;
  }
};

/// @brief Owning polar scan. Holds the samples and per-azimuth metadata in contiguous
/// vectors; `view()` gives the cheap non-owning form every algorithm takes.
template <ScanSample Sample>
class polar_scan {
 public:
  using sample_type = Sample;

  polar_scan() = default;
  /// An all-zero scan of the given size with evenly spaced encoder angles.
  polar_scan(std::size_t azimuth_count, std::size_t bin_count, double range_resolution,
             double range_offset = 0.0, std::uint32_t encoder_size = navtech_encoder_size)
      : samples_(azimuth_count * bin_count, Sample{}),
        timestamps_us_(azimuth_count, 0),
        azimuths_rad_(azimuth_count, 0.0),
        encoders_(azimuth_count, 0),
        flags_(azimuth_count, oxford_valid_flag),
        azimuth_count_(azimuth_count),
        bin_count_(bin_count),
        encoder_size_(encoder_size),
        range_resolution_(range_resolution),
        range_offset_(range_offset) {
    for (std::size_t a = 0; a < azimuth_count; ++a) {
      set_encoder(a, static_cast<std::uint16_t>(a * encoder_size / azimuth_count));
    }
  }

  [[nodiscard]] polar_scan_view<Sample> view() const noexcept {
    return {samples_, azimuth_count_, bin_count_,        timestamps_us_, azimuths_rad_, encoders_,
            flags_,   encoder_size_,  range_resolution_, range_offset_,  timestamp_us_};
  }
  // NOLINTNEXTLINE(google-explicit-constructor): a scan is usable wherever a view is.
  operator polar_scan_view<Sample>() const noexcept { return view(); }

  [[nodiscard]] std::size_t azimuth_count() const noexcept { return azimuth_count_; }
  [[nodiscard]] std::size_t bin_count() const noexcept { return bin_count_; }
  [[nodiscard]] bool empty() const noexcept { return azimuth_count_ == 0 || bin_count_ == 0; }

  [[nodiscard]] std::span<Sample> row(std::size_t a) noexcept {
    assert(a < azimuth_count_);
    return std::span<Sample>(samples_).subspan(a * bin_count_, bin_count_);
  }
  [[nodiscard]] std::span<const Sample> row(std::size_t a) const noexcept { return view().row(a); }
  [[nodiscard]] Sample& at(std::size_t a, std::size_t bin) noexcept {
    assert(a < azimuth_count_ && bin < bin_count_);
    return samples_[a * bin_count_ + bin];
  }
  [[nodiscard]] Sample at(std::size_t a, std::size_t bin) const noexcept {
    return view().at(a, bin);
  }

  [[nodiscard]] std::span<Sample> samples() noexcept { return samples_; }
  [[nodiscard]] std::span<const Sample> samples() const noexcept { return samples_; }
  [[nodiscard]] std::span<std::int64_t> timestamps_us() noexcept { return timestamps_us_; }
  [[nodiscard]] std::span<const std::int64_t> timestamps_us() const noexcept {
    return timestamps_us_;
  }
  [[nodiscard]] std::span<const double> azimuths_rad() const noexcept { return azimuths_rad_; }
  [[nodiscard]] std::span<const std::uint16_t> encoders() const noexcept { return encoders_; }
  [[nodiscard]] std::span<std::uint8_t> flags() noexcept { return flags_; }
  [[nodiscard]] std::span<const std::uint8_t> flags() const noexcept { return flags_; }

  /// Sets azimuth `a`'s encoder count and its angle `enc * 2*pi / encoder_size`.
  void set_encoder(std::size_t a, std::uint16_t encoder) noexcept {
    assert(a < azimuth_count_);
    encoders_[a] = encoder;
    azimuths_rad_[a] = encoder_to_angle(encoder, encoder_size_);
  }
  /// Sets an angle that need not fall on an encoder step (RADIATE, simulators). The stored
  /// encoder becomes the nearest count, so PNG output stays meaningful.
  void set_azimuth(std::size_t a, double angle_rad) noexcept {
    assert(a < azimuth_count_);
    azimuths_rad_[a] = angle_rad;
    const double counts = std::round(angle_rad * encoder_size_ / (2.0 * std::numbers::pi));
    const double wrapped =
        std::fmod(std::fmod(counts, encoder_size_) + encoder_size_, encoder_size_);
    encoders_[a] = static_cast<std::uint16_t>(wrapped);
  }

  [[nodiscard]] std::uint32_t encoder_size() const noexcept { return encoder_size_; }
  [[nodiscard]] double range_resolution() const noexcept { return range_resolution_; }
  [[nodiscard]] double range_offset() const noexcept { return range_offset_; }
  [[nodiscard]] std::int64_t timestamp_us() const noexcept { return timestamp_us_; }
  void set_range_resolution(double metres_per_bin) noexcept { range_resolution_ = metres_per_bin; }
  void set_range_offset(double metres) noexcept { range_offset_ = metres; }
  void set_timestamp_us(std::int64_t t) noexcept { timestamp_us_ = t; }

  [[nodiscard]] static double encoder_to_angle(std::uint16_t encoder,
                                               std::uint32_t encoder_size) noexcept {
    return static_cast<double>(encoder) * 2.0 * std::numbers::pi /
           static_cast<double>(encoder_size);
  }

  friend bool operator==(const polar_scan&, const polar_scan&) = default;

 private:
  std::vector<Sample> samples_;
  std::vector<std::int64_t> timestamps_us_;
  std::vector<double> azimuths_rad_;
  std::vector<std::uint16_t> encoders_;
  std::vector<std::uint8_t> flags_;
  std::size_t azimuth_count_ = 0;
  std::size_t bin_count_ = 0;
  std::uint32_t encoder_size_ = navtech_encoder_size;
  double range_resolution_ = 0.0;
  double range_offset_ = 0.0;
  std::int64_t timestamp_us_ = 0;
};

/// Checks the invariants every algorithm relies on and throws input_error naming the
/// first one broken (`where` names the source, e.g. the file).
template <ScanSample Sample>
void validate(const polar_scan_view<Sample>& scan, const std::string& where = "polar scan") {
  const std::size_t n = scan.azimuth_count;
  if (scan.samples.size() != n * scan.bin_count)
    throw input_error(where, "sample count does not match azimuths x bins");
  if (scan.timestamps_us.size() != n || scan.azimuths_rad.size() != n)
    throw input_error(where, "per-azimuth metadata does not match the azimuth count");
  if (!(scan.range_resolution > 0.0) || !std::isfinite(scan.range_resolution))
    throw input_error(where, "range resolution must be a positive finite number");
  if (!std::isfinite(scan.range_offset)) throw input_error(where, "range offset is not finite");
  for (std::size_t a = 1; a < n; ++a) {
    if (scan.timestamps_us[a] < scan.timestamps_us[a - 1])
      throw input_error(where, "timestamps go backwards at azimuth " + std::to_string(a));
  }
  if constexpr (std::is_same_v<Sample, float>) {
    for (std::size_t i = 0; i < scan.samples.size(); ++i) {
      if (!std::isfinite(scan.samples[i]))
        throw input_error(where, "non-finite sample at azimuth " +
                                     std::to_string(i / scan.bin_count) + ", bin " +
                                     std::to_string(i % scan.bin_count));
    }
  }
}

}  // namespace radar_extract
