// SPDX-License-Identifier: BSD-3-Clause
// radar_extract.kitti_errors / pyboreas_errors on numpy arrays of poses, and read_kitti_poses.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <radar_extract/eval/kitti_metrics.hpp>
#include <radar_extract/eval/planar_projection.hpp>
#include <radar_extract/eval/pyboreas_metrics.hpp>
#include <radar_extract/io/kitti_poses.hpp>

#include "bindings.hpp"

namespace radar_extract::python {

namespace {

/// Poses float64[N, 4, 4] or [N, 3, 4] (KITTI rows) as 4x4 matrices.
std::vector<Eigen::Matrix4d> poses_of(const py::object& value, const char* name) {
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
  if (!a || a.ndim() != 3 || !(a.shape(1) == 4 || a.shape(1) == 3) || a.shape(2) != 4)
    throw input_error(name, "must be an array of poses of shape (N, 4, 4) or (N, 3, 4)");
  const auto r = a.unchecked<3>();
  std::vector<Eigen::Matrix4d> out(static_cast<std::size_t>(a.shape(0)),
                                   Eigen::Matrix4d::Identity());
  for (py::ssize_t k = 0; k < a.shape(0); ++k)
    for (py::ssize_t i = 0; i < a.shape(1); ++i)
      for (py::ssize_t j = 0; j < 4; ++j) out[static_cast<std::size_t>(k)](i, j) = r(k, i, j);
  return out;
}

std::vector<double> lengths_of(const py::object& lengths) {
  if (lengths.is_none()) return eval::kitti_options{}.lengths_m;
  return lengths.cast<std::vector<double>>();
}

py::array segments_to_numpy(const std::vector<eval::segment_error>& segments) {
  py::dict spec;
  spec["names"] = py::make_tuple("first_frame", "last_frame", "rotation_per_m", "translation_per_m",
                                 "length_m", "speed_mps");
  spec["formats"] = py::make_tuple("u8", "u8", "f8", "f8", "f8", "f8");
  spec["offsets"] = py::make_tuple(
      offsetof(eval::segment_error, first_frame), offsetof(eval::segment_error, last_frame),
      offsetof(eval::segment_error, rotation_per_m),
      offsetof(eval::segment_error, translation_per_m), offsetof(eval::segment_error, length_m),
      offsetof(eval::segment_error, speed_mps));
  spec["itemsize"] = sizeof(eval::segment_error);
  const py::dtype dtype = py::dtype::from_args(spec);
  py::array out(dtype, std::vector<py::ssize_t>{static_cast<py::ssize_t>(segments.size())});
  if (!segments.empty())
    std::memcpy(out.mutable_data(), segments.data(), segments.size() * sizeof(segments[0]));
  return out;
}

}  // namespace

void bind_eval(py::module_& m) {
  using eval::kitti_result;
  py::class_<kitti_result>(m, "KittiResult", R"doc(
KITTI odometry errors: ``translation_error`` (mean t_err/L, a ratio), ``rotation_error`` (mean
r_err/L, rad/m), the same as ``translation_percent`` and ``rotation_deg_per_m``, and every
segment (a structured array of the devkit's errors/<seq>.txt columns).
)doc")
      .def_readonly("translation_error", &kitti_result::translation_error)
      .def_readonly("rotation_error", &kitti_result::rotation_error)
      .def_property_readonly("translation_percent", &kitti_result::translation_percent)
      .def_property_readonly("rotation_deg_per_m", &kitti_result::rotation_deg_per_m)
      .def_property_readonly("segments",
                             [](const kitti_result& r) { return segments_to_numpy(r.segments); })
      .def_property_readonly("empty", &kitti_result::empty,
                             "no segment was long enough (trajectory shorter than 100 m)")
      .def(
          "by_length",
          [](const kitti_result& r) {
            py::list out;
            for (const auto& b : eval::errors_by_length(r)) {
              py::dict d;
              d["length_m"] = b.key;
              d["segments"] = b.count;
              d["translation_error"] = b.translation_error;
              d["rotation_error"] = b.rotation_error;
              out.append(d);
            }
            return out;
          },
          "mean errors per segment length (lengths with more than 2.5 segments), as evaluate "
          "prints them")
      .def("__repr__", [](const kitti_result& r) {
        return "<radar_extract.KittiResult t_err " + std::to_string(r.translation_percent()) +
               " %, r_err " + std::to_string(r.rotation_deg_per_m()) + " deg/m, " +
               std::to_string(r.segments.size()) + " segments>";
      });

  m.def(
      "kitti_errors",
      [](const py::object& gt, const py::object& est, const py::object& lengths_m, std::size_t step,
         double frame_period_s, const std::string& arithmetic, bool planar,
         const std::string& plane_normal) {
        eval::kitti_options o;
        o.lengths_m = lengths_of(lengths_m);
        o.step_frames = step;
        o.frame_period_s = frame_period_s;
        if (arithmetic == "double")
          o.arithmetic = eval::kitti_arithmetic::double_precision;
        else if (arithmetic != "devkit")
          throw input_error("arithmetic '" + arithmetic + "'", "unknown; valid: devkit, double");
        const auto normal = eval::parse_plane_normal(plane_normal, "kitti_errors: plane_normal");
        const auto g = poses_of(gt, "kitti_errors: gt");
        const auto e = poses_of(est, "kitti_errors: est");
        py::gil_scoped_release release;
        if (!planar)
          return eval::kitti_errors(std::span<const Eigen::Matrix4d>(g),
                                    std::span<const Eigen::Matrix4d>(e), o);
        // As evaluate --planar: each trajectory projected in its first body frame.
        trajectory gt_path, est_path;
        for (std::size_t i = 0; i < g.size(); ++i)
          gt_path.push_back({static_cast<std::int64_t>(i), Eigen::Isometry3d(g[i])});
        for (std::size_t i = 0; i < e.size(); ++i)
          est_path.push_back({static_cast<std::int64_t>(i), Eigen::Isometry3d(e[i])});
        return eval::kitti_errors_planar(gt_path, est_path, o, normal);
      },
      py::arg("gt"), py::arg("est"), py::kw_only(), py::arg("lengths_m") = py::none(),
      py::arg("step") = 10, py::arg("frame_period_s") = 0.1, py::arg("arithmetic") = "devkit",
      py::arg("planar") = false, py::arg("plane_normal") = "auto",
      R"doc(The KITTI devkit procedure (evaluate_odometry.cpp) on poses T_world_k, one to one:
gt and est are float64 arrays (N, 4, 4) or (N, 3, 4). Defaults are the devkit's: lengths
100..800 m, first frames every 10, float arithmetic ("double" for KISS-ICP / pyboreas style);
planar=True evaluates the SE(2) projections, each trajectory relative to its first pose onto the
plane normal to body axis plane_normal ("auto", "x", "y", "z": eval::kitti_errors_planar). The
same figures as the `evaluate` program.)doc");

  m.def(
      "pyboreas_errors",
      [](const py::object& gt, const py::object& est, const std::string& dimension,
         std::size_t step, const py::object& lengths_m) {
        eval::pyboreas_options o;
        if (dimension == "spatial")
          o.dimension = eval::pyboreas_dimension::spatial;
        else if (dimension != "planar")
          throw input_error("dimension '" + dimension + "'", "unknown; valid: planar, spatial");
        o.step_frames = step;
        o.lengths_m = lengths_of(lengths_m);
        const auto g = poses_of(gt, "pyboreas_errors: gt");
        const auto e = poses_of(est, "pyboreas_errors: est");
        py::gil_scoped_release release;
        return eval::pyboreas_errors(std::span<const Eigen::Matrix4d>(g),
                                     std::span<const Eigen::Matrix4d>(e), o);
      },
      py::arg("gt"), py::arg("est"), py::kw_only(), py::arg("dimension") = "planar",
      py::arg("step") = 0, py::arg("lengths_m") = py::none(),
      R"doc(pyboreas' calc_sequence_errors on poses T_world_k (sensor -> world, one to one):
"planar" (radar, SE(2) through the SE(3) log, step 4) or "spatial" (step 10); step 0 picks
pyboreas' choice. The same figures as `evaluate --format boreas` on aligned poses.)doc");

  m.def(
      "read_kitti_poses",
      [](const std::filesystem::path& path) {
        std::vector<Eigen::Isometry3d> poses;
        {
          py::gil_scoped_release release;
          poses = io::read_kitti_poses(path);
        }
        const auto n = static_cast<py::ssize_t>(poses.size());
        py::array_t<double> out({n, py::ssize_t{4}, py::ssize_t{4}});
        auto r = out.mutable_unchecked<3>();
        for (py::ssize_t k = 0; k < n; ++k) {
          const Eigen::Matrix4d p = poses[static_cast<std::size_t>(k)].matrix();
          for (py::ssize_t i = 0; i < 4; ++i)
            for (py::ssize_t j = 0; j < 4; ++j) r(k, i, j) = p(i, j);
        }
        return out;
      },
      py::arg("path"), "A KITTI pose file (12 values per line) as float64[N, 4, 4].");
}

}  // namespace radar_extract::python
