// SPDX-License-Identifier: BSD-3-Clause
// libFuzzer target: the PNG readers (Navtech, generic, RADIATE) on arbitrary bytes.
// Only input_error may escape a reader; anything else (crash, other exception, sanitizer
// report) is a bug. Inputs are also tried with their chunk CRCs repaired, so mutations
// get past libpng's checksum test into the decoder and the layout checks.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>
#include <vector>

#include <zlib.h>

#include <radar_extract/error.hpp>
#include <radar_extract/io/navtech_png.hpp>
#include <radar_extract/io/png_image.hpp>
#include <radar_extract/io/radiate.hpp>

namespace {

std::uint32_t load_be32(const std::byte* p) {
  return (std::to_integer<std::uint32_t>(p[0]) << 24U) |
         (std::to_integer<std::uint32_t>(p[1]) << 16U) |
         (std::to_integer<std::uint32_t>(p[2]) << 8U) | std::to_integer<std::uint32_t>(p[3]);
}

void fix_crcs(std::vector<std::byte>& png) {
  std::size_t pos = 8;
  while (pos + 12 <= png.size()) {
    const std::size_t len = load_be32(png.data() + pos);
    if (len > png.size() - pos - 12) break;
    const auto* chunk = reinterpret_cast<const Bytef*>(png.data() + pos + 4);
    const auto crc =
        static_cast<std::uint32_t>(crc32(crc32(0L, Z_NULL, 0), chunk, static_cast<uInt>(len + 4)));
    std::byte* out = png.data() + pos + 8 + len;
    for (int k = 0; k < 4; ++k) out[k] = static_cast<std::byte>((crc >> (24 - 8 * k)) & 0xffU);
    pos += len + 12;
  }
}

void check_navtech(std::span<const std::byte> bytes) {
  namespace io = radar_extract::io;
  try {
    const auto scan = io::read_navtech_png_memory(bytes, "1547131046353776.png");
    radar_extract::validate(scan.view(), "fuzz");
    // Whatever reads must write and read back identically.
    const auto again = io::write_navtech_png_memory(scan);
    io::navtech_png_options same;
    same.range_resolution = scan.range_resolution();
    same.range_offset = scan.range_offset();
    if (!(io::read_navtech_png_memory(again, "1547131046353776.png", same) == scan)) std::abort();
  } catch (const radar_extract::input_error&) {
  }
  try {
    io::navtech_png_options opt;
    opt.range_resolution = 0.1;
    opt.encoder_size = 4096;
    (void)io::read_navtech_png_memory(bytes, "scan.png", opt);
  } catch (const radar_extract::input_error&) {
  }
  try {
    (void)io::read_png_memory(bytes, "image.png");
  } catch (const radar_extract::input_error&) {
  }
  try {
    (void)io::read_radiate_png_memory(bytes, "000001.png", 0);
  } catch (const radar_extract::input_error&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::byte> bytes(reinterpret_cast<const std::byte*>(data), size);
  check_navtech(bytes);
  std::vector<std::byte> fixed(bytes.begin(), bytes.end());
  fix_crcs(fixed);
  check_navtech(fixed);
  return 0;
}
