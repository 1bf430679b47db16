// python/convert.hpp - the one conversion between the simulator's C++ values and what
// Python sees: configurations from a path or a table of overrides, scenarios and episode
// records as dicts, observations as dicts of numpy arrays (what a policy may look at) and
// the true state apart from them (info). Every value read from Python is checked here
// and refused with an InputError naming the field (the module turns it into ValueError).
#pragma once
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <string>

#include "app/world_cache.hpp"
#include "sim/config.hpp"
#include "sim/environment.hpp"
#include "sim/observation.hpp"
#include "sim/optimal/fuel_optimal.hpp"
#include "sim/scenario.hpp"

namespace pinpoint::python {

namespace py = pybind11;

// None: the embedded defaults; a str or os.PathLike: that TOML file (load_config, as
// `pinpoint eval --config`); a dict {"section.key": value}: those keys over the defaults.
Config config_from(const py::object& config);
// The module's worlds: the objects of one interpreter (environments, vector environments,
// guidance) share the world of a configuration while any of them holds it, as the threads
// and the navigating guidance of one `pinpoint eval` run do.
WorldCache& module_worlds();

py::dict scenario_dict(const Scenario& s);
// A dict with the keys of scenario_dict (id, r0_m, v0_mps, g_scale, m0_scale,
// failure_axis, failure_factor), checked by the simulator's validate_scenario.
Scenario scenario_from(const py::handle& obj, const std::string& where);

// The policy's view of one step: frame (S, S) float32 when the camera is on, altimeter
// (2,) float64 [altitude_m, vz_mps], altimeter_valid bool, t float [s].
py::dict observation_dict(const Observation& obs);
// The true state: r_m, v_mps, gravity_mps2 (3,) float64, m_kg float.
py::dict state_dict(const Truth& truth);
// An Observation rebuilt from observation_dict's keys (the same bits) and, when `info`
// is not None, the true state from its "state" dict (the laws that fly the true state).
Observation observation_from(const py::handle& obs, const py::handle& info);

py::dict record_dict(const EpisodeRecord& r);
py::dict step_info_dict(const StepInfo& info);
py::dict optimal_dict(const OptimalTrajectory& t, double exhaust_velocity_mps);

// A space description: {"shape": shape, "dtype": dtype, "low": low, "high": high}.
py::dict space(const py::tuple& shape, const char* dtype, const py::object& low, const py::object& high);
// The observation and action spaces of one environment of `config`; `batch` > 0 puts
// that leading dimension in front of every shape (a VecEnv's batches).
py::dict observation_space(const Config& config, int batch = 0);
py::dict action_space(const Config& config, int batch = 0);

// A seed: a Python or numpy integer in [0, 2^64); InputError naming `field`.
uint64_t seed_from(const py::handle& obj, const std::string& field);
// An integer (Python or numpy, not a bool); InputError naming `field`.
int64_t int_from(const py::handle& obj, const std::string& field);
// A (3,) float64 vector from anything numpy converts, finite; InputError naming `field`.
Vec3 vec3_from(const py::handle& obj, const std::string& field);
// True when the episode ended by a limit of the simulation rather than by the descent:
// the time limit or the edge of the terrain model (Gymnasium's "truncated").
bool truncated(const EpisodeRecord& r);

}  // namespace pinpoint::python
