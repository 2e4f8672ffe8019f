// SPDX-License-Identifier: BSD-3-Clause
// Shared pieces of the Python module `radar_extract`: the scan wrapper every binding takes,
// numpy conversions, and the per-area binding functions module.cpp calls.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <radar_extract/extractors/any_extractor.hpp>
#include <radar_extract/point_cloud.hpp>
#include <radar_extract/polar_scan.hpp>
#include <radar_extract/se2.hpp>

namespace radar_extract::python {

namespace py = pybind11;

/// `key = value` parameters in order: the type of `extractors::parameter_map`, spelt out so
/// that only extract.cpp includes the registry (it instantiates all 13 extractors).
using parameter_map = std::vector<std::pair<std::string, std::string>>;

/// `extractors::make_extractor` (defined in extract.cpp, the one TU with the registry).
[[nodiscard]] extractors::any_extractor make_extractor(const std::string& name,
                                                       std::string_view preset,
                                                       const parameter_map& params);

/// @brief A polar scan as Python sees it: it either owns a `polar_scan` (read from a file or
/// simulated) or views numpy arrays it keeps alive. Never copied or moved once made (the view
/// points into its members), so Python holds it by unique pointer.
class py_scan {
 public:
  /// Takes ownership of a scan made in C++.
  explicit py_scan(polar_scan<std::uint8_t> owned);
  /// Views numpy arrays (kept alive); missing per-azimuth fields get defaults.
  py_scan(const py::array& bins, double range_resolution, const py::object& azimuths_rad,
          const py::object& timestamps_us, double range_offset, const py::object& timestamp_us,
          std::uint32_t encoder_size);
  py_scan(const py_scan&) = delete;
  py_scan& operator=(const py_scan&) = delete;
  py_scan(py_scan&&) = delete;
  py_scan& operator=(py_scan&&) = delete;
  ~py_scan() = default;

  [[nodiscard]] const polar_scan_view<std::uint8_t>& view() const noexcept { return view_; }
  /// True when the samples live in a C++ scan (their numpy views are then read-only).
  [[nodiscard]] bool owns_samples() const noexcept { return owned_ != nullptr; }
  /// The numpy arrays the scan views (empty handles for an owned scan).
  py::object bins_array, timestamps_array, azimuths_array;

 private:
  std::unique_ptr<const polar_scan<std::uint8_t>> owned_;
  std::vector<std::uint16_t> encoders_;
  std::vector<std::uint8_t> flags_;
  polar_scan_view<std::uint8_t> view_;
};

/// The numpy structured dtype of `radar_point` (fields azimuth_index, timestamp_us, range_m,
/// azimuth_rad, x_m, y_m, intensity at the struct's own offsets, so no copy is needed).
[[nodiscard]] py::dtype point_dtype();
/// Hands the points to numpy without copying (the vector moves into the array's owner).
[[nodiscard]] py::array points_to_numpy(std::vector<radar_point>&& points);

/// Python keyword values as registry text: bool -> true/false, int, float (round-trip repr),
/// str as is; anything else raises TypeError naming the key.
[[nodiscard]] std::string parameter_text(const std::string& key, const py::handle& value);
/// `**params` (plus an optional fidelity) as an ordered registry parameter map.
[[nodiscard]] parameter_map parameters_of(const py::dict& params, const py::object& fidelity);

/// A 3x3 SE(2) matrix, a 4x4 matrix as numpy (copies: 9 or 16 doubles).
[[nodiscard]] py::array_t<double> to_numpy(const se2& pose);
[[nodiscard]] py::array_t<double> to_numpy(const Eigen::Matrix4d& m);

void bind_scan(py::module_& m);
void bind_extractors(py::module_& m);
void bind_odometry(py::module_& m);
void bind_eval(py::module_& m);
void bind_sim(py::module_& m);
void bind_benchmark(py::module_& m);

}  // namespace radar_extract::python
