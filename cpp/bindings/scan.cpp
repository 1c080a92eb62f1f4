// Bindings of scans: many points of a stage sequence on all cores, the GIL released.
#include "common.hpp"

namespace divecore_bindings {

void bind_scan(py::module_& m) {
  py::class_<divecore::ScanResult>(m, "_ScanResult")
      .def_readonly("points", &divecore::ScanResult::points)
      .def_readonly("stages", &divecore::ScanResult::stages)
      .def_readonly("completed", &divecore::ScanResult::completed)
      .def_readonly("rhs_calls", &divecore::ScanResult::rhs_calls)
      .def_readonly("fallbacks", &divecore::ScanResult::fallbacks)
      .def("arrays", [](divecore::ScanResult& r) {
        // Each vector moves into the numpy array that owns it: no copy of the (large) results.
        const auto array = [](std::vector<double>& v) {
          auto* owned = new std::vector<double>(std::move(v));
          py::capsule free(owned, [](void* p) { delete static_cast<std::vector<double>*>(p); });
          return py::array_t<double>(static_cast<py::ssize_t>(owned->size()), owned->data(), free);
        };
        py::dict d("energy"_a = array(r.energy), "end"_a = array(r.end), "duration"_a = array(r.duration),
                   "somersaults"_a = array(r.somersaults), "twists"_a = array(r.twists));
        if (r.stage_energy.size() > 0) {
          d["stage_energy"] = array(r.stage_energy);
          d["stage_area"] = array(r.stage_area);
          d["stage_dynamic_phase"] = array(r.stage_dynamic_phase);
          d["stage_somersaults"] = array(r.stage_somersaults);
          d["stage_twists"] = array(r.stage_twists);
          d["stage_end_energy"] = array(r.stage_end_energy);
        }
        return d;
      });

  m.def("_scan", [](const divecore::Body& body, const std::vector<divecore::Stage>& stages, const Eigen::Vector3d& L0,
                    const std::vector<std::tuple<std::string, int, std::vector<double>, double>>& axes, double rtol, double atol,
                    int threads, bool summaries, bool integrals) {
    std::vector<divecore::ScanAxis> list;
    for (const auto& [name, stage, values, calibration] : axes) {
      divecore::ScanAxis a;
      if (name == "duration") {
        a.parameter = divecore::ScanParameter::duration;
      } else if (name == "l") {
        a.parameter = divecore::ScanParameter::momentum;
      } else if (name == "shape_time") {
        a.parameter = divecore::ScanParameter::shape_time;
      } else {
        throw std::invalid_argument("scan: parameter '" + name + "' is not one of duration, l, shape_time");
      }
      a.stage = stage;
      a.values = values;
      a.calibration = calibration;
      list.push_back(std::move(a));
    }
    divecore::RunOptions options;
    options.rtol = rtol;
    options.atol = atol;

    divecore::detail::require_finite("scan", "rtol", rtol);
    divecore::detail::require_in(rtol > 0, "scan", "rtol", rtol, "(0, inf)");
    divecore::detail::require_in(atol > 0, "scan", "atol", atol, "(0, inf)");
    py::gil_scoped_release release;
    return divecore::scan(body, stages, L0, list, options, threads, summaries, integrals);
  }, "body"_a, "stages"_a, "L0"_a, "axes"_a, "rtol"_a, "atol"_a, "threads"_a, "summaries"_a, "integrals"_a);
}

}  // namespace divecore_bindings
