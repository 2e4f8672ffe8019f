// SPDX-License-Identifier: BSD-3-Clause
// radar_extract.Scan, read_navtech_png and the numpy conversions the other bindings share.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <radar_extract/error.hpp>
#include <radar_extract/io/cartesian_render.hpp>
#include <radar_extract/io/navtech_png.hpp>

#include "bindings.hpp"

namespace radar_extract::python {

namespace {

/// A read-only 1-D or 2-D numpy view of C++ memory, keeping `owner` alive.
template <class T>
py::array read_only_view(const T* data, std::vector<py::ssize_t> shape, const py::handle& owner) {
  std::vector<py::ssize_t> strides(shape.size(), static_cast<py::ssize_t>(sizeof(T)));
  if (shape.size() == 2) strides[0] = shape[1] * static_cast<py::ssize_t>(sizeof(T));
  py::array a(py::dtype::of<T>(), std::move(shape), std::move(strides), data, owner);
  a.attr("flags").attr("writeable") = false;
  return a;
}

/// `value` as a C-contiguous 1-D array of T with `count` entries (copied only if needed).
template <class T>
py::array_t<T> per_azimuth(const py::object& value, std::size_t count, const char* field) {
  auto a = py::array_t<T, py::array::c_style | py::array::forcecast>::ensure(value);
  if (!a) throw input_error(std::string("Scan.") + field, "not convertible to a numpy array");
  if (a.ndim() != 1 || static_cast<std::size_t>(a.shape(0)) != count)
    throw input_error(
        std::string("Scan.") + field,
        "must be a 1-D array with one entry per azimuth (" + std::to_string(count) + ")");
  return a;
}

bool is_integer_array(const py::object& value) {
  const py::array a = py::array::ensure(value);
  if (!a) return false;
  const char kind = a.dtype().kind();
  return kind == 'i' || kind == 'u';
}

}  // namespace

py_scan::py_scan(polar_scan<std::uint8_t> owned)
    : owned_(std::make_unique<const polar_scan<std::uint8_t>>(std::move(owned))),
      view_(owned_->view()) {}

py_scan::py_scan(const py::array& bins, double range_resolution, const py::object& azimuths_rad,
                 const py::object& timestamps_us, double range_offset,
                 const py::object& timestamp_us, std::uint32_t encoder_size) {
  if (bins.ndim() != 2)
    throw input_error("Scan.bins", "must be a 2-D array (azimuths x range bins), got " +
                                       std::to_string(bins.ndim()) + " dimension(s)");
  if (bins.dtype().kind() != 'u' || bins.dtype().itemsize() != 1)
    throw input_error("Scan.bins",
                      "must be uint8 (the Navtech byte scale, 0.5 dB per step); convert with "
                      "np.clip(b, 0, 255).astype(np.uint8)");
  if (encoder_size == 0 || encoder_size > 65536U)
    throw input_error("Scan.encoder_size", "must be in 1..65536");
  // A non-contiguous view (a slice) is copied once into a contiguous array.
  auto samples = py::array_t<std::uint8_t, py::array::c_style>::ensure(bins);
  const auto rows = static_cast<std::size_t>(samples.shape(0));
  const auto cols = static_cast<std::size_t>(samples.shape(1));
  bins_array = samples;

  encoders_.resize(rows);
  flags_.assign(rows, oxford_valid_flag);
  py::array_t<double> angles;
  if (azimuths_rad.is_none()) {
    // Evenly spaced encoder steps, as the C++ polar_scan constructor.
    angles = py::array_t<double>(static_cast<py::ssize_t>(rows));
    auto* a = angles.mutable_data();
    for (std::size_t i = 0; i < rows; ++i) {
      encoders_[i] = static_cast<std::uint16_t>(i * encoder_size / rows);
      a[i] = polar_scan<std::uint8_t>::encoder_to_angle(encoders_[i], encoder_size);
    }
  } else {
    angles = per_azimuth<double>(azimuths_rad, rows, "azimuths_rad");
    const double* a = angles.data();
    for (std::size_t i = 0; i < rows; ++i) {
      if (!std::isfinite(a[i]))
        throw input_error("Scan.azimuths_rad", "not finite at azimuth " + std::to_string(i));
      // The nearest encoder count, as polar_scan::set_azimuth, so PNG output stays meaningful.
      const double counts = std::round(a[i] * encoder_size / (2.0 * std::numbers::pi));
      encoders_[i] = static_cast<std::uint16_t>(
          std::fmod(std::fmod(counts, encoder_size) + encoder_size, encoder_size));
    }
  }
  std::optional<std::int64_t> stamp;
  if (!timestamp_us.is_none()) stamp = timestamp_us.cast<std::int64_t>();
  py::array_t<std::int64_t> times;
  if (timestamps_us.is_none()) {
    times = py::array_t<std::int64_t>(static_cast<py::ssize_t>(rows));
    std::fill_n(times.mutable_data(), rows, stamp.value_or(0));
  } else {
    if (!is_integer_array(timestamps_us))
      throw input_error("Scan.timestamps_us", "must hold integers (microseconds)");
    times = per_azimuth<std::int64_t>(timestamps_us, rows, "timestamps_us");
  }
  if (!stamp) stamp = rows > 0 ? times.data()[0] : 0;
  azimuths_array = angles;
  timestamps_array = times;

  view_.samples = {samples.data(), rows * cols};
  view_.azimuth_count = rows;
  view_.bin_count = cols;
  view_.timestamps_us = {times.data(), rows};
  view_.azimuths_rad = {angles.data(), rows};
  view_.encoders = encoders_;
  view_.flags = flags_;
  view_.encoder_size = encoder_size;
  view_.range_resolution = range_resolution;
  view_.range_offset = range_offset;
  view_.timestamp_us = *stamp;
  validate(view_, "Scan");
}

py::dtype point_dtype() {
  // Built once and never freed: numpy may still hold it while the interpreter shuts down.
  static const py::dtype* const dtype = [] {
    py::dict spec;
    spec["names"] = py::make_tuple("azimuth_index", "timestamp_us", "range_m", "azimuth_rad", "x_m",
                                   "y_m", "intensity");
    spec["formats"] = py::make_tuple("u4", "i8", "f8", "f8", "f8", "f8", "f4");
    spec["offsets"] = py::make_tuple(
        offsetof(radar_point, azimuth_index), offsetof(radar_point, timestamp_us),
        offsetof(radar_point, range_m), offsetof(radar_point, azimuth_rad),
        offsetof(radar_point, x_m), offsetof(radar_point, y_m), offsetof(radar_point, intensity));
    spec["itemsize"] = sizeof(radar_point);
    return new py::dtype(py::dtype::from_args(spec));
  }();
  return *dtype;
}

py::array points_to_numpy(std::vector<radar_point>&& points) {
  const std::vector<py::ssize_t> stride{static_cast<py::ssize_t>(sizeof(radar_point))};
  if (points.empty()) return py::array(point_dtype(), std::vector<py::ssize_t>{0}, stride);
  auto owned = std::make_unique<std::vector<radar_point>>(std::move(points));
  const std::vector<py::ssize_t> shape{static_cast<py::ssize_t>(owned->size())};
  py::capsule owner(owned.get(), [](void* p) { delete static_cast<std::vector<radar_point>*>(p); });
  auto* data = owned.release()->data();
  return py::array(point_dtype(), shape, stride, data, owner);
}

std::string parameter_text(const std::string& key, const py::handle& value) {
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  if (py::isinstance<py::float_>(value)) return py::repr(value).cast<std::string>();
  if (py::hasattr(value, "__index__"))
    return py::str(py::int_(py::reinterpret_borrow<py::object>(value)));
  if (py::hasattr(value, "__float__"))
    return py::repr(py::float_(py::reinterpret_borrow<py::object>(value))).cast<std::string>();
  throw py::type_error("parameter '" + key + "': expected a bool, number or str, got " +
                       py::str(py::type::of(value).attr("__name__")).cast<std::string>());
}

parameter_map parameters_of(const py::dict& params, const py::object& fidelity) {
  parameter_map out;
  if (!fidelity.is_none()) out.emplace_back("fidelity", parameter_text("fidelity", fidelity));
  for (const auto& [key, value] : params) {
    const auto name = py::str(key).cast<std::string>();
    out.emplace_back(name, parameter_text(name, value));
  }
  return out;
}

py::array_t<double> to_numpy(const se2& pose) {
  py::array_t<double> a({3, 3});
  const Eigen::Matrix3d m = pose.matrix();
  auto r = a.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < 3; ++i)
    for (py::ssize_t j = 0; j < 3; ++j) r(i, j) = m(i, j);
  return a;
}

py::array_t<double> to_numpy(const Eigen::Matrix4d& m) {
  py::array_t<double> a({4, 4});
  auto r = a.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < 4; ++i)
    for (py::ssize_t j = 0; j < 4; ++j) r(i, j) = m(i, j);
  return a;
}

namespace {

/// The navtech_png_options of a named layout ("auto": from the bin count, as the C++ reader).
polar_scan<std::uint8_t> read_with_layout(const std::filesystem::path& path,
                                          const std::string& layout,
                                          std::optional<double> resolution,
                                          std::optional<double> offset,
                                          std::uint32_t encoder_size) {
  io::navtech_png_options o;
  o.encoder_size = encoder_size;
  bool boreas_time_resolution = false;
  if (layout == "oxford") {
    o.range_resolution = io::oxford_range_resolution;
    o.range_offset = 0.0;
  } else if (layout == "boreas") {
    // The resolution depends on the scan time (firmware upgrade): set after reading.
    o.range_resolution = io::boreas_old_range_resolution;
    o.range_offset = io::boreas_range_offset;
    boreas_time_resolution = !resolution.has_value();
  } else if (layout == "boreas-rt") {
    o.range_resolution = io::boreas_rt_range_resolution;
    o.range_offset = io::boreas_range_offset;
  } else if (layout != "auto") {
    throw input_error("layout '" + layout + "'", "unknown; valid: auto, oxford, boreas, boreas-rt");
  }
  if (resolution) o.range_resolution = resolution;
  if (offset) o.range_offset = offset;
  auto scan = io::read_navtech_png(path, o);
  if (boreas_time_resolution)
    scan.set_range_resolution(io::boreas_range_resolution(scan.timestamp_us()));
  return scan;
}

py::array cartesian_image(const py_scan& s, double extent_m, double metres_per_pixel, double low,
                          double high, double gamma, const std::string& mode) {
  io::cartesian_render_options o;
  o.extent_m = extent_m;
  o.metres_per_pixel = metres_per_pixel;
  if (mode == "nearest")
    o.interpolation = io::polar_interpolation::nearest;
  else if (mode != "bilinear")
    throw input_error("interpolation '" + mode + "'", "unknown; valid: bilinear, nearest");
  auto img = std::make_unique<io::image>();
  {
    py::gil_scoped_release release;
    o.contrast = io::auto_contrast(s.view(), low, high, gamma);
    *img = io::render_cartesian(s.view(), o);
  }
  const auto h = static_cast<py::ssize_t>(img->height), w = static_cast<py::ssize_t>(img->width);
  py::capsule owner(img.get(), [](void* p) { delete static_cast<io::image*>(p); });
  auto* data = img.release()->pixels.data();
  return py::array_t<std::uint8_t>({h, w, py::ssize_t{3}}, {w * 3, py::ssize_t{3}, py::ssize_t{1}},
                                   data, owner);
}

}  // namespace

void bind_scan(py::module_& m) {
  py::class_<py_scan>(m, "Scan", R"doc(
A polar radar scan: ``bins`` (azimuths x range bins, uint8 on the Navtech half-dB scale) with
per-azimuth ``timestamps_us`` and ``azimuths_rad``; the range of bin j is
``j * range_resolution + range_offset`` metres.

Made by ``read_navtech_png`` or ``simulate`` (the C++ scan owns the samples; the arrays are
read-only views of it, valid as long as any of them or the scan lives), or from numpy arrays,
which the scan then views without copying (C-contiguous uint8 bins; a slice is copied once).
)doc")
      .def(py::init([](const py::array& bins, double range_resolution,
                       const py::object& azimuths_rad, const py::object& timestamps_us,
                       double range_offset, const py::object& timestamp_us,
                       std::uint32_t encoder_size) {
             return std::make_unique<py_scan>(bins, range_resolution, azimuths_rad, timestamps_us,
                                              range_offset, timestamp_us, encoder_size);
           }),
           py::arg("bins"), py::kw_only(), py::arg("range_resolution"),
           py::arg("azimuths_rad") = py::none(), py::arg("timestamps_us") = py::none(),
           py::arg("range_offset") = 0.0, py::arg("timestamp_us") = py::none(),
           py::arg("encoder_size") = navtech_encoder_size,
           "A scan over numpy arrays. Default azimuths: evenly spaced encoder steps; default "
           "timestamps: all equal to timestamp_us (default 0); default timestamp_us: the first "
           "azimuth's. Raises ValueError naming the bad field.")
      .def_property_readonly(
          "bins",
          [](const py::object& self) -> py::object {
            const auto& s = self.cast<const py_scan&>();
            if (!s.owns_samples()) return s.bins_array;
            const auto& v = s.view();
            return read_only_view(
                v.samples.data(),
                {static_cast<py::ssize_t>(v.azimuth_count), static_cast<py::ssize_t>(v.bin_count)},
                self);
          },
          "uint8 array (azimuth_count, bin_count), a view of the scan's samples")
      .def_property_readonly(
          "timestamps_us",
          [](const py::object& self) -> py::object {
            const auto& s = self.cast<const py_scan&>();
            if (!s.owns_samples()) return s.timestamps_array;
            const auto& v = s.view();
            return read_only_view(v.timestamps_us.data(),
                                  {static_cast<py::ssize_t>(v.azimuth_count)}, self);
          },
          "int64 array: each azimuth's timestamp (microseconds)")
      .def_property_readonly(
          "azimuths_rad",
          [](const py::object& self) -> py::object {
            const auto& s = self.cast<const py_scan&>();
            if (!s.owns_samples()) return s.azimuths_array;
            const auto& v = s.view();
            return read_only_view(v.azimuths_rad.data(),
                                  {static_cast<py::ssize_t>(v.azimuth_count)}, self);
          },
          "float64 array: each azimuth's angle (radians, from the encoder)")
      .def_property_readonly(
          "encoders",
          [](const py::object& self) {
            const auto& v = self.cast<const py_scan&>().view();
            return read_only_view(v.encoders.data(), {static_cast<py::ssize_t>(v.azimuth_count)},
                                  self);
          },
          "uint16 array: each azimuth's raw encoder count")
      .def_property_readonly(
          "flags",
          [](const py::object& self) {
            const auto& v = self.cast<const py_scan&>().view();
            return read_only_view(v.flags.data(), {static_cast<py::ssize_t>(v.azimuth_count)},
                                  self);
          },
          "uint8 array: each azimuth's flag byte (Oxford: 255 = valid)")
      .def_property_readonly(
          "range_resolution", [](const py_scan& s) { return s.view().range_resolution; },
          "metres per bin")
      .def_property_readonly(
          "range_offset", [](const py_scan& s) { return s.view().range_offset; },
          "metres added to every range")
      .def_property_readonly(
          "timestamp_us", [](const py_scan& s) { return s.view().timestamp_us; },
          "the scan's own timestamp (microseconds; Navtech: the file name)")
      .def_property_readonly(
          "encoder_size", [](const py_scan& s) { return s.view().encoder_size; },
          "encoder counts per revolution")
      .def_property_readonly("azimuth_count",
                             [](const py_scan& s) { return s.view().azimuth_count; })
      .def_property_readonly("bin_count", [](const py_scan& s) { return s.view().bin_count; })
      .def_property_readonly(
          "ranges_m",
          [](const py_scan& s) {
            const auto& v = s.view();
            py::array_t<double> r(static_cast<py::ssize_t>(v.bin_count));
            for (std::size_t j = 0; j < v.bin_count; ++j)
              r.mutable_data()[j] = v.range_of_bin(static_cast<double>(j));
            return r;
          },
          "float64 array: the range of every bin (a new array)")
      .def("to_cartesian", &cartesian_image, py::kw_only(), py::arg("extent_m") = 75.0,
           py::arg("metres_per_pixel") = 0.25, py::arg("low") = 0.5, py::arg("high") = 0.999,
           py::arg("gamma") = 1.0, py::arg("interpolation") = "bilinear",
           "The scan as a Cartesian RGB image (uint8, side x side x 3) centred on the sensor, "
           "+x (forward) up and +y right, covering +-side*metres_per_pixel/2 metres; black and "
           "white at the `low` and `high` quantiles of the samples. For matplotlib: "
           "imshow(img, extent=(-h, h, -h, h)) with h = side*metres_per_pixel/2, then plot "
           "points at (y_m, x_m).")
      .def(
          "write_png",
          [](const py_scan& s, const std::filesystem::path& path) {
            py::gil_scoped_release release;
            io::write_navtech_png(path, s.view());
          },
          py::arg("path"),
          "Writes the scan as a Navtech polar PNG (name it <timestamp_us>.png to keep the "
          "scan timestamp).")
      .def("__repr__", [](const py_scan& s) {
        const auto& v = s.view();
        return "<radar_extract.Scan " + std::to_string(v.azimuth_count) + " azimuths x " +
               std::to_string(v.bin_count) + " bins, " + std::to_string(v.range_resolution) +
               " m/bin, t=" + std::to_string(v.timestamp_us) + " us>";
      });

  m.def(
      "read_navtech_png",
      [](const std::filesystem::path& path, const std::string& layout,
         std::optional<double> range_resolution, std::optional<double> range_offset,
         std::uint32_t encoder_size) {
        std::optional<polar_scan<std::uint8_t>> scan;
        {
          py::gil_scoped_release release;
          scan = read_with_layout(path, layout, range_resolution, range_offset, encoder_size);
        }
        return std::make_unique<py_scan>(std::move(*scan));
      },
      py::arg("path"), py::kw_only(), py::arg("layout") = "auto",
      py::arg("range_resolution") = py::none(), py::arg("range_offset") = py::none(),
      py::arg("encoder_size") = navtech_encoder_size,
      R"doc(Reads a Navtech polar PNG (11 metadata bytes, then the bins, per row).

layout: "auto" (from the bin count: 3768 Oxford 0.0432 m; 3360 Boreas, resolution from the scan
time, offset -0.31 m; 6848 Boreas-RT 0.0438 m), or "oxford", "boreas", "boreas-rt" to force
one whatever the bin count. range_resolution / range_offset override the layout's.
Raises ValueError naming the file and the problem.)doc");
}

}  // namespace radar_extract::python
