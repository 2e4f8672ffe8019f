// SPDX-License-Identifier: BSD-3-Clause
#include <filesystem>
#include <fstream>
#include <string>

#include <doctest/doctest.h>

#include <radar_extract/io/output_paths.hpp>

namespace fs = std::filesystem;
namespace io = radar_extract::io;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(RADAR_EXTRACT_TEST_OUTPUT_DIR) / "output_paths";
  fs::create_directories(dir / "seq" / "radar");
  std::ofstream(dir / "in.png") << "x";
  std::ofstream(dir / "seq" / "radar" / "1.png") << "x";
  return dir / name;
}

}  // namespace

TEST_CASE("output_paths: distinct outputs beside the inputs pass") {
  CHECK_NOTHROW(io::check_output_paths(
      {{"INPUT", scratch("in.png")}},
      {{"--out", scratch("a.csv")}, {"--image", scratch("a.png")}, {"--plot", ""}}));
}

TEST_CASE("output_paths: an output naming an input, by any spelling, is refused") {
  const auto in = scratch("in.png");
  for (const fs::path& out :
       {in, in.parent_path() / "." / "in.png", in.parent_path() / "seq" / ".." / "in.png"})
    CHECK_THROWS_WITH_AS(io::check_output_paths({{"INPUT", in}}, {{"--out", out}}),
                         doctest::Contains("is also the input INPUT"), radar_extract::input_error);
  const auto link = scratch("link.png");
  fs::remove(link);
  fs::create_symlink(in, link);
  CHECK_THROWS_AS(io::check_output_paths({{"INPUT", in}}, {{"--image", link}}),
                  radar_extract::input_error);
}

TEST_CASE("output_paths: outputs inside an input folder, shared outputs and folders are refused") {
  const auto seq = scratch("seq");
  CHECK_THROWS_WITH_AS(
      io::check_output_paths({{"--dataset", seq}}, {{"--plot", seq / "radar.timestamps"}}),
      doctest::Contains("is inside the input folder"), radar_extract::input_error);
  const std::string shared = "--plot " + scratch("./t.tum").string() + ": is also the output --out";
  CHECK_THROWS_WITH_AS(
      io::check_output_paths({}, {{"--out", scratch("t.tum")}, {"--plot", scratch("./t.tum")}}),
      doctest::Contains(shared.c_str()), radar_extract::input_error);
  CHECK_THROWS_WITH_AS(io::check_output_paths({}, {{"--out", seq}}),
                       doctest::Contains("is a folder"), radar_extract::input_error);
  // A sibling folder whose name starts with the input folder's is not inside it.
  CHECK_NOTHROW(io::check_output_paths({{"--dataset", seq}}, {{"--out", scratch("seq2.tum")}}));
  if (fs::exists("/dev/null"))
    CHECK_NOTHROW(io::check_output_paths({}, {{"--out", "/dev/null"}, {"--plot", "/dev/null"}}));
}
