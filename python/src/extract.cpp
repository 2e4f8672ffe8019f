// SPDX-License-Identifier: BSD-3-Clause
// radar_extract.extractors(), Extractor and extract(): the registry of the 13 extractors.
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>

#include <radar_extract/concepts.hpp>
#include <radar_extract/extractors/registry.hpp>

#include "bindings.hpp"

namespace radar_extract::python {

static_assert(std::is_same_v<parameter_map, extractors::parameter_map>);

extractors::any_extractor make_extractor(const std::string& name, std::string_view preset,
                                         const parameter_map& params) {
  return extractors::make_extractor(name, preset, params);
}

namespace {

/// A registry extractor made once from (name, preset, parameters) and reused on many scans.
struct py_extractor {
  std::string name;
  std::string preset;
  extractors::parameter_map parameters;
  extractors::any_extractor extractor;
};

py_extractor make(const std::string& name, const std::string& preset, const py::object& fidelity,
                  const py::dict& params) {
  py_extractor e{name, preset, parameters_of(params, fidelity), {}};
  e.extractor = extractors::make_extractor(e.name, e.preset, e.parameters);
  return e;
}

py::array run(const extractors::any_extractor& x, const py_scan& scan) {
  point_cloud cloud;
  {
    py::gil_scoped_release release;
    cloud.scan_timestamp_us = scan.view().timestamp_us;
    x.extract(scan.view(), cloud);
  }
  return points_to_numpy(std::move(cloud.points));
}

py::dict as_dict(const extractors::parameter_map& values) {
  py::dict d;
  for (const auto& [k, v] : values) d[py::str(k)] = v;
  return d;
}

}  // namespace

void bind_extractors(py::module_& m) {
  m.attr("point_dtype") = point_dtype();

  m.def(
      "extractors",
      [] {
        const auto& reg = extractors::registry::builtin();
        py::dict out;
        for (const auto& name : reg.names()) {
          const auto& entry = reg.entry(name);
          py::dict parameters, presets;
          for (const auto& [p, help] : entry.parameters) parameters[py::str(p)] = help;
          for (const auto preset : extractors::preset_names) {
            try {
              presets[py::str(std::string(preset))] = as_dict(reg.resolve(name, preset));
            } catch (const input_error&) {
              // This extractor has no such preset: it is left out of the listing.
            }
          }
          py::dict d;
          d["description"] = entry.description;
          d["parameters"] = parameters;
          d["presets"] = presets;
          out[py::str(name)] = d;
        }
        return out;
      },
      R"doc(The 13 built-in extractors: {name: {"description", "parameters": {name: help},
"presets": {"paper-F1" | "paper-F2" | "defaults": {parameter: value}}}}.)doc");

  py::class_<py_extractor>(m, "Extractor", R"doc(
A registry extractor made once and reused: ``Extractor("os", preset="paper-F2", k=40)``.
Parameters are applied after the preset, in order; ``fidelity`` is "paper" or "as_coded".
Bad names, presets, parameters or values raise ValueError with the registry's message.
)doc")
      .def(py::init([](const std::string& name, const std::string& preset,
                       const py::object& fidelity,
                       const py::kwargs& params) { return make(name, preset, fidelity, params); }),
           py::arg("name"), py::kw_only(), py::arg("preset") = "", py::arg("fidelity") = py::none())
      .def(
          "extract",
          [](const py_extractor& e, const py_scan& scan) { return run(e.extractor, scan); },
          py::arg("scan"),
          "The points of one scan as a structured array of radar_extract.point_dtype "
          "(in the extractor's order; no copy: the array owns the C++ points).")
      .def("__call__",
           [](const py_extractor& e, const py_scan& scan) { return run(e.extractor, scan); })
      .def_property_readonly("name", [](const py_extractor& e) { return e.name; })
      .def_property_readonly("preset", [](const py_extractor& e) { return e.preset; })
      .def_property_readonly(
          "parameters",
          [](const py_extractor& e) {
            return as_dict(extractors::registry::builtin().resolve(e.name, e.preset, e.parameters));
          },
          "every parameter's value after the preset and the overrides")
      .def("__repr__", [](const py_extractor& e) {
        return "<radar_extract.Extractor " + e.name +
               (e.preset.empty() ? std::string() : " preset=" + e.preset) + ">";
      });

  m.def(
      "extract",
      [](const py_scan& scan, const std::string& name, const std::string& preset,
         const py::object& fidelity, const py::kwargs& params) {
        extractors::parameter_map values = parameters_of(params, fidelity);
        point_cloud cloud;
        {
          py::gil_scoped_release release;
          const auto x = extractors::make_extractor(name, preset, values);
          cloud.scan_timestamp_us = scan.view().timestamp_us;
          x.extract(scan.view(), cloud);
        }
        return points_to_numpy(std::move(cloud.points));
      },
      py::arg("scan"), py::arg("name"), py::kw_only(), py::arg("preset") = "",
      py::arg("fidelity") = py::none(),
      R"doc(Runs extractor `name` (one of extractors()) on `scan` with `preset` ("paper-F1",
"paper-F2", "defaults" or "" = defaults), then the keyword parameters in order. Returns a
structured array (azimuth_index, timestamp_us, range_m, azimuth_rad, x_m, y_m, intensity) in the
extractor's order. Raises ValueError with the registry's message for a bad name, preset,
parameter or value.)doc");
}

}  // namespace radar_extract::python
