// SPDX-License-Identifier: BSD-3-Clause
// libFuzzer target: the text readers (Boreas, Oxford, KITTI, TUM, benchmark poses and the
// timestamp files). The first byte picks the reader, the rest is the file. Only
// input_error may escape; exact formats must also survive write -> read unchanged.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>

#include <radar_extract/error.hpp>
#include <radar_extract/io/boreas_benchmark_poses.hpp>
#include <radar_extract/io/boreas_poses.hpp>
#include <radar_extract/io/kitti_poses.hpp>
#include <radar_extract/io/oxford_odometry.hpp>
#include <radar_extract/io/oxford_sequence.hpp>
#include <radar_extract/io/radiate.hpp>
#include <radar_extract/io/tum_poses.hpp>

namespace io = radar_extract::io;

namespace {

template <class Read, class Write>
void round_trip(const std::string& text, Read read, Write write) {
  std::istringstream in(text);
  const auto first = read(in);
  std::stringstream out;
  write(out, first);
  if (!(read(out) == first)) std::abort();
}

void run(unsigned selector, const std::string& text) {
  switch (selector % 7U) {
    case 0:
      round_trip(
          text, [](std::istream& in) { return io::read_boreas_poses(in, "radar_poses.csv"); },
          [](std::ostream& out, const auto& v) { io::write_boreas_poses(out, v); });
      break;
    case 1:
      round_trip(
          text, [](std::istream& in) { return io::read_oxford_odometry(in, "radar_odometry.csv"); },
          [](std::ostream& out, const auto& v) { io::write_oxford_odometry(out, v); });
      break;
    case 2: {
      std::istringstream in(text);
      const auto poses = io::read_kitti_poses(in, "poses.txt");
      std::stringstream out;
      io::write_kitti_poses(out, poses);
      const auto back = io::read_kitti_poses(out, "poses.txt");
      if (back.size() != poses.size()) std::abort();
      for (std::size_t k = 0; k < poses.size(); ++k)
        if (back[k].matrix() != poses[k].matrix()) std::abort();
      break;
    }
    case 3: {
      std::istringstream in(text);
      const auto traj = io::read_tum_poses(in, "traj.tum");
      std::stringstream out;
      io::write_tum_poses(out, traj);
      const auto back = io::read_tum_poses(out, "traj.tum");
      if (back.size() != traj.size()) std::abort();
      for (std::size_t k = 0; k < traj.size(); ++k)
        if (back[k].timestamp_us != traj[k].timestamp_us) std::abort();
      break;
    }
    case 4: {
      std::istringstream in(text);
      const auto traj = io::read_boreas_benchmark_poses(in, "pred.txt");
      std::stringstream out;
      io::write_boreas_benchmark_poses(out, traj);
      const auto back = io::read_boreas_benchmark_poses(out, "pred.txt");
      if (back.size() != traj.size()) std::abort();
      for (std::size_t k = 0; k < traj.size(); ++k)
        if (back[k].timestamp_us != traj[k].timestamp_us ||
            back[k].pose.matrix() != traj[k].pose.matrix())
          std::abort();
      break;
    }
    case 5: {
      std::istringstream in(text);
      const auto frames = io::read_radiate_timestamps(in, "Navtech_Polar.txt");
      std::stringstream out;
      io::write_radiate_timestamps(out, frames);
      if (!(io::read_radiate_timestamps(out, "Navtech_Polar.txt") == frames)) std::abort();
      break;
    }
    default: {
      std::istringstream in(text);
      (void)io::read_oxford_timestamps(in, "radar.timestamps");
      break;
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    run(data[0], text);
  } catch (const radar_extract::input_error&) {
  }
  return 0;
}
