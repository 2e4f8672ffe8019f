// SPDX-License-Identifier: BSD-3-Clause
// radar_extract._benchmark: the C++ side of tests/python/bench_extract.py, timed in C++ in the
// same process, so the Python binding's overhead is measured against the very same code.
#include <chrono>
#include <cstddef>
#include <string>

#include <radar_extract/concepts.hpp>

#include "bindings.hpp"

namespace radar_extract::python {

void bind_benchmark(py::module_& m) {
  auto b = m.def_submodule("_benchmark", "C++ timings for the binding-overhead benchmark");
  b.def(
      "cpp_extract_seconds",
      [](const py_scan& scan, const std::string& name, const std::string& preset,
         std::size_t repeats, bool make_each_call) {
        py::array_t<double> seconds(static_cast<py::ssize_t>(repeats));
        double* out = seconds.mutable_data();
        std::size_t points = 0;
        {
          py::gil_scoped_release release;
          const auto prebuilt = make_extractor(name, preset, {});
          for (std::size_t i = 0; i < repeats; ++i) {
            const auto start = std::chrono::steady_clock::now();
            // What radar_extract.extract(scan, name, preset=...) runs, without Python.
            const point_cloud cloud = make_each_call
                                          ? extract(make_extractor(name, preset, {}), scan.view())
                                          : extract(prebuilt, scan.view());
            const auto stop = std::chrono::steady_clock::now();
            out[i] = std::chrono::duration<double>(stop - start).count();
            points += cloud.size();
          }
        }
        return py::make_tuple(seconds, points);
      },
      py::arg("scan"), py::arg("name"), py::arg("preset") = "", py::arg("repeats") = 10,
      py::arg("make_each_call") = true,
      "(seconds per call float64[repeats], total points): the C++ make_extractor + extract "
      "(or extract with one prebuilt extractor) on the scan.");
}

}  // namespace radar_extract::python
