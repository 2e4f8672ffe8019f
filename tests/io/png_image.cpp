// SPDX-License-Identifier: BSD-3-Clause
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include <radar_extract/io/png_image.hpp>

#include "support/data.hpp"

namespace io = radar_extract::io;
using radar_extract::input_error;

namespace {

io::image pattern(std::size_t w, std::size_t h, io::pixel_format f) {
  io::image img(w, h, f);
  for (std::size_t i = 0; i < img.pixels.size(); ++i)
    img.pixels[i] = static_cast<std::uint8_t>((i * 37U + i / 7U) & 0xffU);
  return img;
}

}  // namespace

TEST_CASE("png_image: grey and RGB round trips through memory and files") {
  for (const auto f : {io::pixel_format::grey8, io::pixel_format::rgb8}) {
    const auto img = pattern(13, 7, f);
    const auto bytes = io::write_png_memory(img);
    CHECK(io::read_png_memory(bytes, "mem") == img);
    const auto path = radar_extract::test::output_dir() / "png_image_roundtrip.png";
    io::write_png(path, img);
    const auto back = io::read_png(path);
    CHECK(back == img);
    CHECK(back.channels() == static_cast<std::size_t>(f));
  }
}

TEST_CASE("png_image: pixel access addresses row-major storage") {
  io::image img(4, 3, io::pixel_format::rgb8);
  img.pixel(2, 1)[1] = 200;
  CHECK(img.pixels[(1 * 4 + 2) * 3 + 1] == 200);
  CHECK(img.row(1)[2 * 3 + 1] == 200);
}

TEST_CASE("png_image: bad input throws input_error naming the source") {
  const auto dir = radar_extract::test::output_dir();
  CHECK_THROWS_WITH_AS((void)io::read_png(dir / "does_not_exist.png"),
                       doctest::Contains("file not found"), input_error);
  const std::string text = "hello, this is not a png file at all";
  std::vector<std::byte> bytes(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) bytes[i] = static_cast<std::byte>(text[i]);
  CHECK_THROWS_WITH_AS((void)io::read_png_memory(bytes, "text.png"),
                       doctest::Contains("text.png: not a PNG"), input_error);
  auto good = io::write_png_memory(pattern(50, 40, io::pixel_format::grey8));
  good.resize(good.size() / 2);
  CHECK_THROWS_AS((void)io::read_png_memory(good, "half.png"), input_error);
  io::image broken(4, 4, io::pixel_format::grey8);
  broken.pixels.pop_back();
  CHECK_THROWS_AS((void)io::write_png_memory(broken), input_error);
  CHECK_THROWS_AS((void)io::write_png_memory(io::image{}), input_error);
}
