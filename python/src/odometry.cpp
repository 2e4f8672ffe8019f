// SPDX-License-Identifier: BSD-3-Clause
// radar_extract.Odometry: a registry extractor feeding the continuous-time ICP, scan by scan.
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <radar_extract/odometry/pipeline.hpp>
#include <radar_extract/odometry/settings_parameters.hpp>

#include "bindings.hpp"

namespace radar_extract::python {

namespace {

using pipeline = odometry::pipeline<extractors::any_extractor>;

/// The pipeline plus a lock: Python threads may share the object while the GIL is released.
struct py_odometry {
  std::string extractor_name;
  std::unique_ptr<pipeline> odo;
  std::mutex busy;
};

std::vector<std::string> status_names(odometry::scan_status s) {
  std::vector<std::string> names;
  const std::string text = odometry::to_string(s);
  if (text == "ok") return names;
  std::size_t start = 0;
  while (start <= text.size()) {
    const auto bar = text.find('|', start);
    names.push_back(text.substr(start, bar == std::string::npos ? std::string::npos : bar - start));
    if (bar == std::string::npos) break;
    start = bar + 1;
  }
  return names;
}

}  // namespace

void bind_odometry(py::module_& m) {
  using odometry::scan_result;
  py::class_<scan_result>(m, "ScanResult", "The odometry output for one scan.")
      .def_readonly("timestamp_us", &scan_result::timestamp_us, "the scan's own timestamp")
      .def_property_readonly(
          "pose", [](const scan_result& r) { return to_numpy(r.pose); },
          "3x3 SE(2) matrix T_first_current (the sensor pose in the first scan's frame)")
      .def_property_readonly(
          "pose4", [](const scan_result& r) { return to_numpy(r.pose3.matrix()); },
          "the same as a 4x4 SE(3) matrix (z = 0), ready for kitti_errors")
      .def_property_readonly("x", [](const scan_result& r) { return r.pose.x; })
      .def_property_readonly("y", [](const scan_result& r) { return r.pose.y; })
      .def_property_readonly("heading_rad", [](const scan_result& r) { return r.pose.theta; })
      .def_property_readonly(
          "velocity",
          [](const scan_result& r) {
            py::array_t<double> v(3);
            for (py::ssize_t i = 0; i < 3; ++i) v.mutable_data()[i] = r.velocity[i];
            return v;
          },
          "body twist: forward m/s, lateral m/s, yaw rate rad/s")
      .def_readonly("points_used", &scan_result::points_used)
      .def_readonly("matches", &scan_result::matches)
      .def_readonly("iterations", &scan_result::iterations)
      .def_readonly("converged", &scan_result::converged)
      .def_property_readonly(
          "status", [](const scan_result& r) { return static_cast<std::uint32_t>(r.status); },
          "bit flags (0 = ok): 1 first_scan, 2 too_few_points, 4 too_few_matches, "
          "8 degenerate, 16 diverged, 32 not_converged")
      .def_property_readonly(
          "flags", [](const scan_result& r) { return status_names(r.status); },
          "the status flags by name (empty when ok)")
      .def_property_readonly(
          "times_ms",
          [](const scan_result& r) {
            py::dict d;
            d["extract"] = r.times.extract_ms;
            d["association"] = r.times.association_ms;
            d["search"] = r.times.search_ms;
            d["solve"] = r.times.solve_ms;
            d["map"] = r.times.map_ms;
            d["total"] = r.times.total_ms;
            return d;
          },
          "milliseconds per stage")
      .def("__repr__", [](const scan_result& r) {
        return "<radar_extract.ScanResult t=" + std::to_string(r.timestamp_us) +
               " x=" + std::to_string(r.pose.x) + " y=" + std::to_string(r.pose.y) +
               " heading=" + std::to_string(r.pose.theta) + " " + odometry::to_string(r.status) +
               ">";
      });

  py::class_<py_odometry>(m, "Odometry", R"doc(
Radar odometry: a registry extractor turns each scan into points, the Ceres continuous-time ICP
registers them. ``Odometry(extractor="kstrong", preset="paper-F2", extractor_params={"k": 12},
max_iterations=20)``: keyword settings are the C++ ct_icp settings by name
(odometry/settings_parameters.hpp: voxel_size_m, motion_compensation, loss, ...).
Bad names or values raise ValueError.
)doc")
      .def(py::init([](const std::string& extractor, const std::string& preset,
                       const py::object& fidelity, const py::object& extractor_params,
                       const py::kwargs& settings) {
             py::dict params;
             if (!extractor_params.is_none()) params = py::dict(extractor_params);
             const auto values = parameters_of(params, fidelity);
             odometry::ct_icp::settings s;
             for (const auto& [key, value] : settings) {
               const auto name = py::str(key).cast<std::string>();
               odometry::apply_parameter(s, name, parameter_text(name, value));
             }
             auto o = std::make_unique<py_odometry>();
             o->extractor_name = extractor;
             o->odo = std::make_unique<pipeline>(make_extractor(extractor, preset, values), s);
             return o;
           }),
           py::arg("extractor") = "kstrong", py::kw_only(), py::arg("preset") = "",
           py::arg("fidelity") = py::none(), py::arg("extractor_params") = py::none())
      .def(
          "step",
          [](py_odometry& o, const py_scan& scan) {
            py::gil_scoped_release release;
            const std::lock_guard<std::mutex> lock(o.busy);
            return o.odo->process(scan.view());
          },
          py::arg("scan"), "Extracts and registers one scan (scans in time order).")
      .def(
          "trajectory",
          [](py_odometry& o, bool planar) {
            std::vector<scan_result> results;
            {
              py::gil_scoped_release release;
              const std::lock_guard<std::mutex> lock(o.busy);
              results = o.odo->results();
            }
            const auto n = static_cast<py::ssize_t>(results.size());
            const py::ssize_t side = planar ? 3 : 4;
            py::array_t<std::int64_t> times(n);
            py::array_t<double> poses({n, side, side});
            auto p = poses.mutable_unchecked<3>();
            for (py::ssize_t k = 0; k < n; ++k) {
              const auto& r = results[static_cast<std::size_t>(k)];
              times.mutable_data()[k] = r.timestamp_us;
              const Eigen::Matrix4d m4 = r.pose3.matrix();
              const Eigen::Matrix3d m3 = r.pose.matrix();
              for (py::ssize_t i = 0; i < side; ++i)
                for (py::ssize_t j = 0; j < side; ++j) p(k, i, j) = planar ? m3(i, j) : m4(i, j);
            }
            return py::make_tuple(times, poses);
          },
          py::kw_only(), py::arg("planar") = false,
          "(timestamps_us int64[N], poses float64[N, 4, 4]) of every scan so far, in the first "
          "scan's frame; planar=True gives SE(2) poses float64[N, 3, 3].")
      .def(
          "last_points",
          [](py_odometry& o) {
            std::vector<radar_point> points;
            {
              const std::lock_guard<std::mutex> lock(o.busy);
              points = o.odo->last_cloud().points;
            }
            return points_to_numpy(std::move(points));
          },
          "the points of the last scan (sensor frame, a copy), as extract() returns them")
      .def("__len__",
           [](py_odometry& o) {
             const std::lock_guard<std::mutex> lock(o.busy);
             return o.odo->results().size();
           })
      .def_property_readonly("extractor", [](const py_odometry& o) { return o.extractor_name; });

  m.def("odometry_settings", &odometry::settings_parameter_names,
        "The keyword settings Odometry accepts.");
}

}  // namespace radar_extract::python
