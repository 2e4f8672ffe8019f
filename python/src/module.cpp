// SPDX-License-Identifier: BSD-3-Clause
// The Python module `radar_extract`: extractors, odometry, metrics and the simulator on numpy.
#include <radar_extract/error.hpp>
#include <radar_extract/version.hpp>

#include "bindings.hpp"

PYBIND11_MODULE(radar_extract, m) {
  namespace py = pybind11;
  namespace rp = radar_extract::python;
  m.doc() = R"doc(radar_extract: the 13 point-cloud extractors of "The Finer Points", CT-ICP
radar odometry, KITTI / pyboreas metrics and the spinning-radar simulator, from numpy.
Bad input raises radar_extract.InputError, a ValueError whose message names where and why.)doc";
  // Every input_error (the registry's, the readers', the settings') arrives as a ValueError.
  py::register_exception<radar_extract::input_error>(m, "InputError", PyExc_ValueError);
  m.attr("__version__") = std::to_string(RADAR_EXTRACT_VERSION_MAJOR) + "." +
                          std::to_string(RADAR_EXTRACT_VERSION_MINOR) + "." +
                          std::to_string(RADAR_EXTRACT_VERSION_PATCH);
  rp::bind_scan(m);
  rp::bind_extractors(m);
  rp::bind_odometry(m);
  rp::bind_eval(m);
  rp::bind_sim(m);
  rp::bind_benchmark(m);
}
