// The Python module `pinpoint`: the classes and functions of env.hpp and guidance.hpp
// with their documentation (docs/python.md is the API page). Bad input from Python is an
// InputError in C++ and a ValueError in Python, its message naming the field.
#include <pybind11/pybind11.h>

#include "bridge/flight_policy.hpp"
#include "common/error.hpp"
#include "python/env.hpp"
#include "python/guidance.hpp"

namespace pinpoint::python {
namespace {

// The flight module as `pinpoint eval --guidance policy [--weights W] --arith A` flies it.
class FlightModule final : public PyGuidance {
 public:
  FlightModule(const py::object& weights, const std::string& arith, const py::object& config)
      : PyGuidance("policy", config, weights, arith) {}
};

const char* const kEnvDoc = R"(The lunar descent environment (Gymnasium API, no gymnasium needed).

Env(config=None, seed=0): config is None (the embedded defaults), a TOML path (as
`pinpoint eval --config`) or a dict {"section.key": value} over the defaults. Under the
master seed S the k-th reset flies episode k of `pinpoint eval --episodes N --seed S`.
  reset(seed=None, options=None) -> (obs, info); options {"episode": k} or {"scenario": dict}
  step(action) -> (obs, reward, terminated, truncated, info); action (3,) thrust [N, target frame]
  render() -> frame (S, S) float32 in [0, 1]
obs: frame (S, S) float32 (with the camera), altimeter (2,) float64 [altitude_m, vz_mps],
altimeter_valid bool, t float [s]. info: episode, t_s, state {r_m, v_mps, m_kg,
gravity_mps2}, scenario, camera conditions; after a step thrust_n, saturated,
reward_terms, violations; at the end record.)";

const char* const kVecEnvDoc = R"(n environments stepped together in C++ threads (the GIL released).

VecEnv(n, config=None, seed=0, threads=0): threads 0 = all cores. Environment i flies
episodes i, i + n, i + 2n, ... of the master seed (the same bits with any thread count).
  reset(seed=None) -> (obs, info)
  step(actions (n, 3) float64 [N]) -> (obs, reward (n,), terminated (n,), truncated (n,), info)
  render() -> frames (n, S, S) float32
A finished episode is reset in the same step: its obs is already the next episode's first,
its record in info["final_*"] (final_episode -1 and NaN where nothing finished).)";

const char* const kGuidanceDoc = R"(A guidance law as `pinpoint eval --guidance NAME` flies it.

Guidance(name, config=None, weights=None, arith="float"): name zemzev, zemzev-informed,
adaptive, adaptive-informed, trn-zemzev, trn-adaptive or policy.
  reset(scenario=None): the start of an episode (the informed laws read the scenario's failure)
  step(obs, info=None) -> (thrust (3,) float64 [N], status int or None); the laws on the
  true state (flies_truth) read it from info["state"].)";

const char* const kFlightDoc = R"(The flight module as `pinpoint eval --guidance policy` flies it.

FlightModule(weights=None, arith="float", config=None): weights None = the shipped header,
else a training checkpoint or a float weight blob (`pinpoint export --blob`); arith
"float" or "fixed" (the quantised twin). step(obs) -> (thrust (3,) float64 [N, target
frame], status: the flight executive's status word, docs/icd.md).)";

void bind_guidance(py::module_& m) {
  py::class_<PyGuidance>(m, "Guidance", kGuidanceDoc)
      .def(py::init<const std::string&, const py::object&, const py::object&, const std::string&>(), py::arg("name"),
           py::arg("config") = py::none(), py::arg("weights") = py::none(), py::arg("arith") = "float")
      .def("reset", &PyGuidance::reset, py::arg("scenario") = py::none())
      .def("step", &PyGuidance::step, py::arg("obs"), py::arg("info") = py::none())
      .def_property_readonly("label", &PyGuidance::label, "What the records call it, e.g. 'policy NAME float'")
      .def_property_readonly("needs_camera", &PyGuidance::needs_camera)
      .def_property_readonly("flies_truth", &PyGuidance::flies_truth, "step() needs info (the true state)");
  py::class_<FlightModule, PyGuidance>(m, "FlightModule", kFlightDoc)
      .def(py::init<const py::object&, const std::string&, const py::object&>(), py::arg("weights") = py::none(),
           py::arg("arith") = "float", py::arg("config") = py::none());
  m.def(
      "zemzev",
      [](const py::object& config, bool informed) {
        return PyGuidance(informed ? "zemzev-informed" : "zemzev", config, py::none(), "float");
      },
      py::arg("config") = py::none(), py::arg("informed") = false,
      "The ZEM/ZEV baseline on the true state (a Guidance).");
  m.def("optimal", &optimal, py::arg("scenario"), py::arg("config") = py::none(),
        "The fuel-optimal descent of a scenario dict, as `pinpoint optimal` solves it: {status, message, fuel_kg, "
        "tf_s, r_m (N+1, 3), v_mps (N+1, 3), m_kg (N+1,), thrust_n (N, 3)} float64.");
  m.def("scenarios", &scenarios, py::arg("count"), py::arg("seed") = 0, py::arg("config") = py::none(),
        py::arg("first") = 0,
        "Scenarios first .. first + count - 1 of `pinpoint eval --seed seed` as dicts {id, r0_m (3,), v0_mps (3,), "
        "g_scale, m0_scale, failure_axis, failure_factor}.");
  m.def("shipped_weights", &shipped_policy_name, "The name of the shipped weight header (flight/generated/).");
  py::class_<CollectorBench>(m, "_CollectorBench", "The training collector's image-mode rollout (speed reference).")
      .def(py::init<int>(), py::arg("threads"))
      .def("collect", &CollectorBench::collect, py::arg("episodes"));
}

}  // namespace

void bind_env(py::module_& m) {
  py::class_<Env>(m, "Env", kEnvDoc)
      .def(py::init<const py::object&, const py::object&>(), py::arg("config") = py::none(), py::arg("seed") = 0)
      .def("reset", &Env::reset, py::arg("seed") = py::none(), py::arg("options") = py::none())
      .def("step", &Env::step, py::arg("action"))
      .def("render", &Env::render)
      .def(
          "close", [](Env&) {}, "Nothing to release (Gymnasium API).")
      .def_property_readonly("observation_space", [](const Env& e) { return observation_space(e.config()); })
      .def_property_readonly("action_space", [](const Env& e) { return action_space(e.config()); })
      .def_property_readonly("seed", &Env::seed, "The master seed of the episodes");
  py::class_<VecEnv>(m, "VecEnv", kVecEnvDoc)
      .def(py::init<int, const py::object&, const py::object&, int>(), py::arg("n"), py::arg("config") = py::none(),
           py::arg("seed") = 0, py::arg("threads") = 0)
      .def("reset", &VecEnv::reset, py::arg("seed") = py::none())
      .def("step", &VecEnv::step, py::arg("actions"))
      .def("render", &VecEnv::render)
      .def(
          "close", [](VecEnv&) {}, "Nothing to release (the threads end with the object).")
      .def_property_readonly("num_envs", &VecEnv::size)
      .def_property_readonly("threads", &VecEnv::threads)
      .def_property_readonly("observation_space",
                             [](const VecEnv& e) { return observation_space(e.config(), e.size()); })
      .def_property_readonly("action_space", [](const VecEnv& e) { return action_space(e.config(), e.size()); })
      .def_property_readonly("single_observation_space", [](const VecEnv& e) { return observation_space(e.config()); })
      .def_property_readonly("single_action_space", [](const VecEnv& e) { return action_space(e.config()); });
}

}  // namespace pinpoint::python

PYBIND11_MODULE(pinpoint, m) {
  namespace pp = pinpoint::python;
  m.doc() = "pinpoint: the lunar descent simulator, its camera and the flight module (docs/python.md)";
  pybind11::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const pinpoint::InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
  pp::bind_env(m);
  pp::bind_guidance(m);
  pybind11::dict bits;
  bits["glide_slope"] = static_cast<unsigned>(pinpoint::kViolationGlideSlope);
  bits["fuel_exhausted"] = static_cast<unsigned>(pinpoint::kViolationFuelExhausted);
  bits["timeout"] = static_cast<unsigned>(pinpoint::kViolationTimeout);
  bits["off_terrain"] = static_cast<unsigned>(pinpoint::kViolationOffTerrain);
  m.attr("VIOLATIONS") = bits;
  m.attr("__version__") = "0.1.0";
}
