// SPDX-License-Identifier: BSD-3-Clause
// radar_extract.simulate(): the built-in simulated datasets, rendered scan by scan on demand.
#include <memory>
#include <mutex>
#include <string>
#include <utility>

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <radar_extract/sim/dataset.hpp>
#include <radar_extract/sim/sequence.hpp>

#include "bindings.hpp"

namespace radar_extract::python {

namespace {

/// A simulated sequence; `[k]` renders scan k (deterministic: the same k gives the same bytes).
struct py_sequence {
  std::unique_ptr<sim::sequence> seq;
  std::mutex busy;  // rendering reuses the simulator's buffers
};

/// One rendered scan and its ground truth (the scan object is shared with Python).
struct py_simulated_scan {
  std::size_t index = 0;
  py::object scan;
  sim::scan_ground_truth truth;
};

sim::sequence_spec pick(const std::string& dataset, const py::object& sequence,
                        std::size_t frames) {
  const sim::dataset_info info = sim::dataset(dataset);
  const std::string wanted = py::str(sequence).cast<std::string>();
  for (std::size_t k = 0; k < info.sequences.size(); ++k) {
    if (wanted != std::to_string(k) && wanted != info.sequences[k].spec.name) continue;
    sim::sequence_spec spec = info.sequences[k].spec;
    if (frames > 0) spec.max_frames = frames;
    return spec;
  }
  std::string names;
  for (std::size_t k = 0; k < info.sequences.size(); ++k)
    names += (names.empty() ? "" : ", ") + std::to_string(k) + " " + info.sequences[k].spec.name;
  throw input_error("simulate: sequence '" + wanted + "'",
                    "not in " + dataset + " (valid: " + names + ")");
}

}  // namespace

void bind_sim(py::module_& m) {
  py::class_<py_simulated_scan>(m, "SimulatedScan", "A simulated scan and its ground truth.")
      .def_readonly("index", &py_simulated_scan::index)
      .def_readonly("scan", &py_simulated_scan::scan, "the radar_extract.Scan")
      .def_property_readonly("timestamp_us",
                             [](const py_simulated_scan& s) { return s.truth.timestamp_us; })
      .def_property_readonly(
          "pose", [](const py_simulated_scan& s) { return to_numpy(s.truth.pose); },
          "3x3 SE(2) T_world_sensor at the scan timestamp")
      .def_property_readonly(
          "pose4",
          [](const py_simulated_scan& s) { return to_numpy(s.truth.pose.to_se3().matrix()); },
          "the same as a 4x4 SE(3) matrix (z = 0)")
      .def_property_readonly(
          "velocity",
          [](const py_simulated_scan& s) {
            return py::make_tuple(s.truth.velocity.forward_mps, s.truth.velocity.yaw_rate_rps);
          },
          "(forward m/s, yaw rate rad/s) at the scan timestamp")
      .def_property_readonly(
          "azimuth_poses",
          [](const py_simulated_scan& s) {
            const auto n = static_cast<py::ssize_t>(s.truth.azimuth_poses.size());
            py::array_t<double> out({n, py::ssize_t{3}});
            auto r = out.mutable_unchecked<2>();
            for (py::ssize_t a = 0; a < n; ++a) {
              const auto& p = s.truth.azimuth_poses[static_cast<std::size_t>(a)];
              r(a, 0) = p.x;
              r(a, 1) = p.y;
              r(a, 2) = p.theta;
            }
            return out;
          },
          "float64[M, 3]: (x, y, heading) of the sensor at each azimuth's time");

  py::class_<py_sequence>(m, "SimulatedSequence", R"doc(
A built-in simulated sequence (see simulate()). ``len(seq)`` scans; ``seq[k]`` renders scan k
(about 16 ms) into a SimulatedScan; iterating renders them in order.
)doc")
      .def("__len__", [](py_sequence& s) { return s.seq->size(); })
      .def(
          "__getitem__",
          [](py_sequence& s, std::ptrdiff_t k) {
            const auto n = static_cast<std::ptrdiff_t>(s.seq->size());
            if (k < 0) k += n;
            if (k < 0 || k >= n) throw py::index_error("scan index out of range");
            sim::simulated_scan out;
            {
              py::gil_scoped_release release;
              const std::lock_guard<std::mutex> lock(s.busy);
              s.seq->render(static_cast<std::size_t>(k), out);
            }
            py_simulated_scan r;
            r.index = out.index;
            r.truth = std::move(out.truth);
            r.scan = py::cast(std::make_unique<py_scan>(std::move(out.scan)));
            return r;
          },
          py::arg("k"))
      .def_property_readonly("name", [](const py_sequence& s) { return s.seq->name(); })
      .def_property_readonly(
          "period_s", [](const py_sequence& s) { return s.seq->sensor().period_s(); },
          "seconds per revolution");

  m.def("datasets", &sim::dataset_names, "The built-in simulated datasets simulate() accepts.");
  m.def(
      "simulate",
      [](const std::string& dataset, const py::object& sequence, std::size_t frames) {
        const sim::sequence_spec spec = pick(dataset, sequence, frames);
        auto s = std::make_unique<py_sequence>();
        {
          py::gil_scoped_release release;
          s->seq = std::make_unique<sim::sequence>(spec);
        }
        return s;
      },
      py::arg("dataset") = "sim-F2-short", py::arg("sequence") = 0, py::arg("frames") = 0,
      R"doc(A built-in simulated sequence (datasets(): sim-F1, sim-F2, sim-F1-short,
sim-F2-short, sim-oxford): `sequence` is its index or name within the dataset (as the
`simulate` program's --sequence), `frames` caps the scan count (0 = the whole drive). Scans are
rendered on demand; each comes with its ground truth.)doc");
}

}  // namespace radar_extract::python
