// Bindings of the kick model (kick_dives.hpp): plain results that divecore.kick_model turns into tables.
#include "common.hpp"

namespace divecore_bindings {

namespace {

divecore::KickMechanism mechanism_from_name(const std::string& name) {
  if (name == "five-stage") return divecore::KickMechanism::five_stage;
  if (name == "nine-stage") return divecore::KickMechanism::nine_stage;
  throw std::invalid_argument("mechanism = '" + name + "' is not one of five-stage, nine-stage");
}

}  // namespace

void bind_kick_dives(py::module_& m) {
  using divecore::KickStage;
  py::class_<KickStage>(m, "_KickStage", "One rigid stage of a kick-model table.")
      .def_readonly("stage", &KickStage::stage)
      .def_readonly("shape", &KickStage::shape)
      .def_readonly("energy", &KickStage::energy)
      .def_readonly("period", &KickStage::period)
      .def_readonly("somersault_rate", &KickStage::somersault_rate)
      .def_readonly("twist_rate", &KickStage::twist_rate)
      .def_readonly("duration", &KickStage::duration)
      .def_readonly("somersaults", &KickStage::somersaults)
      .def_readonly("twists", &KickStage::twists)
      .def_readonly("initial", &KickStage::initial)
      .def_readonly("principal_angle", &KickStage::principal_angle)
      .def_readonly("phase_shift", &KickStage::phase_shift);

  using divecore::KickCoefficients;
  py::class_<KickCoefficients>(m, "_KickCoefficients", "The time coefficients of tab:5stage or tab:9stage (times x l).")
      .def_readonly("tau1_m", &KickCoefficients::tau1_m)
      .def_readonly("tau1_n", &KickCoefficients::tau1_n)
      .def_readonly("tau1_0", &KickCoefficients::tau1_0)
      .def_readonly("total_m", &KickCoefficients::total_m)
      .def_readonly("total_n", &KickCoefficients::total_n)
      .def_readonly("total_0", &KickCoefficients::total_0)
      .def_readonly("period3", &KickCoefficients::period3)
      .def_readonly("period5", &KickCoefficients::period5)
      .def_readonly("phase3", &KickCoefficients::phase3)
      .def_readonly("phase5", &KickCoefficients::phase5);

  using divecore::KickDive;
  py::class_<KickDive>(m, "_KickDive", "A kick-model dive (tab:5stage, tab:9stage): rows, stages and timing formulas.")
      .def_readonly("rows", &KickDive::rows)
      .def_readonly("stages", &KickDive::stages)
      .def_readonly("coefficients", &KickDive::coefficients)
      .def_readonly("somersaults", &KickDive::somersaults)
      .def_readonly("twists", &KickDive::twists)
      .def_readonly("l", &KickDive::l)
      .def_readonly("total_time", &KickDive::total_time)
      .def_readonly("total_somersaults", &KickDive::total_somersaults)
      .def_readonly("total_twists", &KickDive::total_twists)
      .def_readonly("X", &KickDive::X)
      .def_readonly("Y", &KickDive::Y)
      .def_readonly("p", &KickDive::p);

  using divecore::Som2Twi;
  py::class_<Som2Twi>(m, "_Som2Twi", "tab:som2twi: pure somersault to pure twist by kicks.")
      .def_readonly("rows", &Som2Twi::rows)
      .def_readonly("tau7_roots", &Som2Twi::tau7_roots)
      .def_readonly("tau9_roots", &Som2Twi::tau9_roots)
      .def_readonly("L_R", &Som2Twi::L_R)
      .def_readonly("E_R", &Som2Twi::E_R)
      .def_readonly("E_t", &Som2Twi::E_t)
      .def_readonly("T_t", &Som2Twi::T_t)
      .def_readonly("X", &Som2Twi::X)
      .def_readonly("Y", &Som2Twi::Y)
      .def_readonly("p", &Som2Twi::p)
      .def_readonly("l", &Som2Twi::l);

  m.def("_kick_coefficients", [](const divecore::Body& body, const std::string& mechanism) {
    const divecore::KickMechanism mech = mechanism_from_name(mechanism);
    py::gil_scoped_release release;
    return divecore::kick_coefficients(body, mech);
  }, "body"_a, "mechanism"_a);
  m.def("_kick_dive", [](const divecore::Body& body, const std::string& mechanism, double somersaults, int twists, double l) {
    const divecore::KickMechanism mech = mechanism_from_name(mechanism);
    py::gil_scoped_release release;
    return mech == divecore::KickMechanism::five_stage ? divecore::five_stage_kick_dive(body, somersaults, twists, l)
                                                       : divecore::nine_stage_kick_dive(body, somersaults, twists, l);
  }, "body"_a, "mechanism"_a, "somersaults"_a, "twists"_a, "l"_a);
  m.def("_max_twists", [](const divecore::Body& body, double somersaults, const std::string& mechanism, double l) {
    const divecore::KickMechanism mech = mechanism_from_name(mechanism);
    py::gil_scoped_release release;
    return divecore::max_twists(body, somersaults, mech, l);
  }, "body"_a, "somersaults"_a, "mechanism"_a, "l"_a);
  m.def("_kick_timing_curve", [](const divecore::Body& body, const std::string& kick, const Array& tau3, double l) {
    const std::vector<double> taus(tau3.data(), tau3.data() + tau3.size());
    std::vector<double> out;
    {
      py::gil_scoped_release release;
      out = divecore::kick_timing_curve(body, kick, taus, l);
    }
    return Array(static_cast<py::ssize_t>(out.size()), out.data());
  }, "body"_a, "kick"_a, "tau3"_a, "l"_a);
  m.def("_kick_timing_maximum", [](const divecore::Body& body, const std::string& kick, double l) {
    py::gil_scoped_release release;
    return divecore::KickTiming(body, kick, l).maximum();
  }, "body"_a, "kick"_a, "l"_a);
  m.def("_wobbling_threshold", [](const divecore::Body& body, const std::string& kick, double l) {
    return divecore::KickTiming(body, kick, l).wobbling_threshold();
  }, "body"_a, "kick"_a, "l"_a);
  m.def("_som2twi", [](const divecore::Body& body, double l) {
    py::gil_scoped_release release;
    return divecore::som2twi(body, l);
  }, "body"_a, "l"_a);
  m.def("_som2twi_sequence", &divecore::som2twi_stages, "solution"_a, "root"_a, "tau1"_a, "tau11"_a);
}

}  // namespace divecore_bindings
