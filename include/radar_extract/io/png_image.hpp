// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cassert>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include <radar_extract/error.hpp>
#include <radar_extract/io/detail/png_codec.hpp>

namespace radar_extract::io {

/// Pixel layouts an 8-bit PNG image can have here.
enum class pixel_format : std::uint8_t {
  grey8 = 1,  ///< one byte per pixel
  rgb8 = 3,   ///< three bytes per pixel, R G B
};

/// @brief An 8-bit image in memory: `height` rows of `width` pixels, row-major, no padding.
struct image {
  std::size_t width = 0;
  std::size_t height = 0;
  pixel_format format = pixel_format::grey8;
  std::vector<std::uint8_t> pixels;  ///< size width*height*channels()

  image() = default;
  /// A zero-filled image.
  image(std::size_t w, std::size_t h, pixel_format f)
      : width(w), height(h), format(f), pixels(w * h * static_cast<std::size_t>(f), 0) {}

  /// Bytes per pixel.
  [[nodiscard]] std::size_t channels() const noexcept { return static_cast<std::size_t>(format); }
  /// The bytes of row `r`.
  [[nodiscard]] std::span<std::uint8_t> row(std::size_t r) noexcept {
    assert(r < height);
    return std::span<std::uint8_t>(pixels).subspan(r * width * channels(), width * channels());
  }
  /// The bytes of row `r`.
  [[nodiscard]] std::span<const std::uint8_t> row(std::size_t r) const noexcept {
    assert(r < height);
    return std::span<const std::uint8_t>(pixels).subspan(r * width * channels(),
                                                         width * channels());
  }
  /// Pointer to the first byte of pixel (x, y).
  [[nodiscard]] std::uint8_t* pixel(std::size_t x, std::size_t y) noexcept {
    assert(x < width && y < height);
    return pixels.data() + (y * width + x) * channels();
  }
  /// Pointer to the first byte of pixel (x, y).
  [[nodiscard]] const std::uint8_t* pixel(std::size_t x, std::size_t y) const noexcept {
    assert(x < width && y < height);
    return pixels.data() + (y * width + x) * channels();
  }

  friend bool operator==(const image&, const image&) = default;
};

/// Decodes an 8-bit greyscale or RGB PNG from memory; `name` is used in error messages.
/// Other layouts (16-bit, palette, alpha, sub-byte grey) throw input_error.
[[nodiscard]] inline image read_png_memory(std::span<const std::byte> bytes,
                                           const std::string& name) {
  image img;
  const auto header = detail::decode_png(
      bytes, name,
      [&](const detail::png_header& h) {
        if (h.bit_depth != 8)
          throw input_error(
              name, "unsupported PNG bit depth " + std::to_string(h.bit_depth) + " (8-bit only)");
        if (h.color_type != PNG_COLOR_TYPE_GRAY && h.color_type != PNG_COLOR_TYPE_RGB)
          throw input_error(name, "unsupported PNG colour type " + std::to_string(h.color_type) +
                                      " (grey or RGB without alpha only)");
      },
      img.pixels);
  img.width = header.width;
  img.height = header.height;
  img.format = header.color_type == PNG_COLOR_TYPE_RGB ? pixel_format::rgb8 : pixel_format::grey8;
  return img;
}

/// Reads an 8-bit greyscale or RGB PNG file.
[[nodiscard]] inline image read_png(const std::filesystem::path& path) {
  const auto bytes = detail::read_file_bytes(path);
  return read_png_memory(bytes, path.string());
}

/// Encodes an image to PNG bytes.
[[nodiscard]] inline std::vector<std::byte> write_png_memory(const image& img) {
  if (img.pixels.size() != img.width * img.height * img.channels())
    throw input_error("image", "pixel buffer does not match width x height x channels");
  if (img.width > 0x7fffffffU || img.height > 0x7fffffffU)
    throw input_error("image", "image too large for PNG");
  return detail::encode_png(static_cast<std::uint32_t>(img.width),
                            static_cast<std::uint32_t>(img.height), img.channels(),
                            img.pixels.data(), "image");
}

/// Writes an image as a PNG file.
inline void write_png(const std::filesystem::path& path, const image& img) {
  const auto bytes = write_png_memory(img);
  detail::write_file_bytes(path, bytes);
}

}  // namespace radar_extract::io
