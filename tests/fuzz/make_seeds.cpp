// SPDX-License-Identifier: BSD-3-Clause
// Writes the fuzz seed corpus: tiny PNGs made by the library's own writers and short
// text files, one folder per fuzzer (a few KB in all).
#include <cstdint>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include <radar_extract/io/navtech_png.hpp>
#include <radar_extract/io/png_image.hpp>
#include <radar_extract/polar_scan.hpp>

namespace io = radar_extract::io;

namespace {

void put(const std::filesystem::path& path, const std::vector<std::byte>& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
}

void put_text(const std::filesystem::path& path, char selector, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << selector << text;
}

radar_extract::polar_scan<std::uint8_t> scan(std::size_t azimuths, std::size_t bins) {
  radar_extract::polar_scan<std::uint8_t> s(azimuths, bins, 0.1);
  for (std::size_t a = 0; a < azimuths; ++a) {
    s.timestamps_us()[a] = 1547131046353776 + static_cast<std::int64_t>(a) * 625;
    for (std::size_t b = 0; b < bins; ++b) s.at(a, b) = static_cast<std::uint8_t>(a * 16 + b);
  }
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: fuzz_make_seeds OUTPUT_DIR\n");
    return 2;
  }
  try {
    const std::filesystem::path root = argv[1];
    const auto png = root / "navtech_png";
    const auto text = root / "pose_text";
    std::filesystem::create_directories(png);
    std::filesystem::create_directories(text);
    put(png / "navtech_4x20.png", io::write_navtech_png_memory(scan(4, 20)));
    put(png / "navtech_2x3.png", io::write_navtech_png_memory(scan(2, 3)));
    auto backwards = scan(3, 5);
    backwards.timestamps_us()[2] = 0;
    put(png / "navtech_backwards.png", io::write_navtech_png_memory(backwards));
    put(png / "grey_narrow.png", io::write_png_memory(io::image(11, 2, io::pixel_format::grey8)));
    put(png / "rgb_3x2.png", io::write_png_memory(io::image(3, 2, io::pixel_format::rgb8)));

    const std::string boreas =
        "GPSTime,easting,northing,altitude,vel_east,vel_north,vel_up,roll,pitch,heading,angvel_z,"
        "angvel_y,angvel_x\n1630597331060160,623422.85,4848820.46,153.97,-0.0002,0.0002,7e-05,"
        "3.126,0.0318,0.2567,0.0013,-0.0057,0.0011\n";
    put_text(text / "boreas_us.csv", '\0', boreas);
    put_text(text / "boreas_ns.csv", '\0',
             "1628184886551599081,1,2,3,4,5,6,3.13,0.019,0.23,6.8e-05,-0.0008,-0.0049\n");
    put_text(text / "oxford.csv", '\1',
             "source_timestamp,destination_timestamp,x,y,z,roll,pitch,yaw,source_radar_timestamp,"
             "destination_radar_timestamp\n1547131014730417,1547131014477724,0.000269,-0.000270,"
             "-0.000000,-0.000000,-0.000000,0.000011,1547131014603839,1547131014351772\n");
    put_text(text / "kitti.txt", '\2',
             "1 0 0 0 0 1 0 0 0 0 1 0\n0.99 -0.141067 0 1.5 0.141067 0.99 0 -2 0 0 1 0.25\n");
    put_text(
        text / "tum.txt", '\3',
        "# t x y z qx qy qz qw\n1547131046.353776 1 2 3 0 0 0.1 0.995\n1547131047 0 0 0 0 0 0 1\n");
    put_text(text / "benchmark.txt", '\4', "1630597331027681 1 0 0 4.5 0 1 0 -1.25 0 0 1 0.5\n");
    put_text(text / "radiate.txt", '\5', "Frame: 000001 Time: 1574859771.744660272\n");
    put_text(text / "oxford_ts.txt", '\6', "1547131046353776 1\n1547131046606586 1\n");

    // Parameter texts: the first byte picks the range (mod 6) and extractor (mod 13).
    const auto params = root / "parameters";
    std::filesystem::create_directories(params);
    const std::pair<char, std::string> texts[] = {{'\0', "0.25"},
                                                  {'\1', "-1"},
                                                  {'\2', "nan"},
                                                  {'\3', "4.32cm"},
                                                  {'\4', "1e400"},
                                                  {'\5', "18446744073709551616"},
                                                  {'\11', "k=3\nz_min=0.2"},
                                                  {'\0', "threshold=3.5\ncells=16\nguard=2"},
                                                  {'\7', "k=75\nthreshold=0.001"},
                                                  {'\12', "sigma=8\nzq=2.5\nmultipath=true"},
                                                  {'\13', "l_max=400\nmax_range=60"},
                                                  {'\14', "k=12\nr=3.5\nf=1"},
                                                  {'\10', "offset_db=19\nfidelity=as_coded"}};
    int n = 0;
    for (const auto& [selector, body] : texts)
      put_text(params / ("p" + std::to_string(n++) + ".txt"), selector, body);

    // Scenes as simulate --scene reads them.
    const auto scenes = root / "scene_json";
    std::filesystem::create_directories(scenes);
    const std::string scene_texts[] = {
        R"({"walls": [{"a": [-20, 15], "b": [60, 15], "reflectivity_db": 2, "occludes": false}],
            "boxes": [{"centre": [20, -6], "heading_rad": 0.3, "travel": [1, 0], "speed_mps": 2}],
            "poles": [{"centre": [12, 4], "radius_m": 0.2}],
            "clusters": [{"centre": [30, 10], "radius_m": 2, "count": 20, "seed": 3}],
            "drive": {"start": [0, 0, 0.1], "start_us": 1640000000000000,
                      "segments": [{"duration_s": 1.5, "forward_mps": 6, "yaw_rate_rps": 0.1}]}})",
        R"({"drive": {"segments": [{"duration_s": 0.5}]}})",
        R"({"clusters": [{"centre": [1, 1], "count": -1}], "drive": {"segments": [{"duration_s": 1}]}})",
        R"({"drive": {"segments": [{"duration_s": 1e12, "forward_mps": 5}]}})"};
    n = 0;
    for (const auto& scene : scene_texts) {
      std::ofstream out(scenes / ("s" + std::to_string(n++) + ".json"), std::ios::binary);
      out << scene;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz_make_seeds: %s\n", e.what());
    return 1;
  }
  return 0;
}
