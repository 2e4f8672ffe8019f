// SPDX-License-Identifier: BSD-3-Clause
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <doctest/doctest.h>

#include <radar_extract/io/staged_file.hpp>

namespace fs = std::filesystem;
namespace io = radar_extract::io;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(RADAR_EXTRACT_TEST_OUTPUT_DIR) / "staged_file";
  fs::create_directories(dir);
  return dir / name;
}

std::string contents(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::string text(static_cast<std::size_t>(fs::file_size(p)), '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  return text;
}

void put(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

std::size_t entries(const fs::path& dir) {
  return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir), {}));
}

}  // namespace

TEST_CASE("staged_file: the target keeps its old content until commit, then has the new") {
  const auto target = scratch("keep.txt");
  put(target, "old");
  const std::size_t before = entries(target.parent_path());
  {
    io::staged_file out(target);
    CHECK(out.path() != target);
    CHECK(out.path().parent_path() == target.parent_path());
    put(out.path(), "new");
    CHECK(contents(target) == "old");
    out.commit();
  }
  CHECK(contents(target) == "new");
  CHECK(entries(target.parent_path()) == before);  // no temporary left behind
}

TEST_CASE("staged_file: a staged file never committed leaves the target and folder as they were") {
  const auto target = scratch("abandoned.txt");
  put(target, "precious");
  const std::size_t before = entries(target.parent_path());
  {
    io::staged_file out(target);
    put(out.path(), "half");
    CHECK(entries(target.parent_path()) == before + 1);
  }
  CHECK(contents(target) == "precious");
  CHECK(entries(target.parent_path()) == before);
}

TEST_CASE("staged_file: bad targets fail at construction, naming the target") {
  CHECK_THROWS_WITH_AS(io::staged_file(scratch("no_such_folder") / "x.csv"),
                       doctest::Contains("does not exist"), radar_extract::input_error);
  CHECK_THROWS_WITH_AS(io::staged_file(scratch("")), doctest::Contains("is a folder"),
                       radar_extract::input_error);
}

TEST_CASE("staged_file: a device target is written on commit and write errors are reported") {
  if (!fs::exists("/dev/full") || !fs::exists("/dev/null")) {
    MESSAGE("SKIPPED: /dev/full or /dev/null absent");
    return;
  }
  {
    io::staged_file out("/dev/null");
    CHECK(out.path().parent_path() != fs::path("/dev"));
    put(out.path(), "discarded");
    out.commit();
  }
  io::staged_file full("/dev/full");
  put(full.path(), "x,y\n1,2\n");
  CHECK_THROWS_WITH_AS(full.commit(), doctest::Contains("/dev/full: write failed"),
                       radar_extract::input_error);
}
