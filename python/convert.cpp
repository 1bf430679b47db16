#include "python/convert.hpp"

#include <cmath>
#include <cstring>
#include <limits>

#include "common/error.hpp"

namespace pinpoint::python {

namespace {

std::string type_name(const py::handle& obj) { return py::str(py::type::handle_of(obj).attr("__name__")); }

// A dict value as the TOML text with_config_value() parses (bool before int: True is an int).
std::string toml_value(const py::handle& v, const std::string& key) {
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::int_>(v)) return py::str(v);
  if (py::isinstance<py::float_>(v)) return py::repr(v);  // Python's repr round-trips the double
  if (py::isinstance<py::str>(v)) {
    std::string s = "\"";
    for (const char c : v.cast<std::string>()) {
      if (c == '"' || c == '\\') s += '\\';
      s += c;
    }
    return s + "\"";
  }
  throw InputError("config: key '" + key + "': expected a bool, int, float or str, got " + type_name(v));
}

py::dict as_dict(const py::handle& obj, const std::string& where) {
  if (!py::isinstance<py::dict>(obj)) throw InputError(where + ": expected a dict, got " + type_name(obj));
  return py::reinterpret_borrow<py::dict>(obj);
}

py::object item(const py::dict& d, const char* key, const std::string& where) {
  if (!d.contains(key)) throw InputError(where + ": missing field '" + key + "'");
  return d[key];
}

double double_from(const py::handle& obj, const std::string& field) {
  if (!py::isinstance<py::str>(obj) && !py::isinstance<py::bytes>(obj)) {
    try {
      return obj.cast<double>();  // floats, ints and anything with __float__ (numpy scalars)
    } catch (const py::cast_error&) {}
  }
  throw InputError(field + ": expected a number, got " + std::string(py::repr(obj)));
}

}  // namespace

namespace {
// An integer of type T by operator.index (Python and numpy integers, not bools or
// floats); a value outside T fails the cast (a negative seed, one of 2**64).
template <class T>
T index_from(const py::handle& obj, const std::string& field, const char* expected) {
  if (!py::isinstance<py::bool_>(obj)) {
    try {
      return py::module_::import("operator").attr("index")(obj).cast<T>();
    } catch (const py::error_already_set&) {
    } catch (const py::cast_error&) {}
  }
  throw InputError(field + ": expected " + expected + ", got " + std::string(py::repr(obj)));
}
}  // namespace

int64_t int_from(const py::handle& obj, const std::string& field) {
  return index_from<int64_t>(obj, field, "an integer");
}

uint64_t seed_from(const py::handle& obj, const std::string& field) {
  return index_from<uint64_t>(obj, field, "an integer in [0, 2**64)");
}

namespace {

py::array_t<double> vec3_array(const Vec3& v) {
  py::array_t<double> a(3);
  for (int i = 0; i < 3; ++i) a.mutable_at(i) = v[i];
  return a;
}

}  // namespace

WorldCache& module_worlds() {
  static WorldCache worlds;  // the module's, for the interpreter's lifetime
  return worlds;
}

Config config_from(const py::object& config) {
  if (config.is_none()) return Config{};
  if (py::isinstance<py::dict>(config)) {
    Config c;
    for (const auto& kv : py::reinterpret_borrow<py::dict>(config)) {
      if (!py::isinstance<py::str>(kv.first))
        throw InputError("config: keys are 'section.key' strings, got " + type_name(kv.first));
      const std::string key = kv.first.cast<std::string>();
      c = with_config_value(c, key, toml_value(kv.second, key), "config");
    }
    validate_config(c, "config");
    return c;
  }
  py::object os = py::module_::import("os");
  if (py::isinstance<py::str>(config) || py::isinstance(config, os.attr("PathLike"))) {
    return load_config(py::str(os.attr("fspath")(config)).cast<std::string>());
  }
  throw InputError("config: expected None, a TOML file path or a dict of 'section.key' values, got " +
                   type_name(config));
}

Vec3 vec3_from(const py::handle& obj, const std::string& field) {
  py::array_t<double, py::array::c_style | py::array::forcecast> a;
  try {
    a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(obj);
  } catch (const py::error_already_set&) {}
  if (!a || a.ndim() != 1 || a.shape(0) != 3) {
    throw InputError(field + ": expected 3 numbers (shape (3,)), got " + std::string(py::repr(obj)));
  }
  const Vec3 v(a.at(0), a.at(1), a.at(2));
  if (!v.allFinite()) throw InputError(field + ": values must be finite, got " + std::string(py::repr(obj)));
  return v;
}

bool truncated(const EpisodeRecord& r) { return (r.violations & (kViolationTimeout | kViolationOffTerrain)) != 0; }

py::dict scenario_dict(const Scenario& s) {
  py::dict d;
  d["id"] = s.id;
  d["r0_m"] = vec3_array(s.r0_m);
  d["v0_mps"] = vec3_array(s.v0_mps);
  d["g_scale"] = s.g_scale;
  d["m0_scale"] = s.m0_scale;
  d["failure_axis"] = s.failure_axis;
  d["failure_factor"] = s.failure_factor;
  return d;
}

Scenario scenario_from(const py::handle& obj, const std::string& where) {
  const py::dict d = as_dict(obj, where);
  Scenario s;
  s.id = int_from(item(d, "id", where), where + ".id");
  s.r0_m = vec3_from(item(d, "r0_m", where), where + ".r0_m");
  s.v0_mps = vec3_from(item(d, "v0_mps", where), where + ".v0_mps");
  s.g_scale = double_from(item(d, "g_scale", where), where + ".g_scale");
  s.m0_scale = double_from(item(d, "m0_scale", where), where + ".m0_scale");
  s.failure_axis = static_cast<int>(int_from(item(d, "failure_axis", where), where + ".failure_axis"));
  s.failure_factor = double_from(item(d, "failure_factor", where), where + ".failure_factor");
  validate_scenario(s, where);
  return s;
}

py::dict observation_dict(const Observation& obs) {
  py::dict d;
  if (obs.camera.size > 0) {
    py::array_t<float> frame({obs.camera.size, obs.camera.size});
    std::memcpy(frame.mutable_data(), obs.camera.pixels.data(), obs.camera.pixels.size() * sizeof(float));
    d["frame"] = frame;
    d["sun_dir"] = vec3_array(obs.camera.sun_dir);
  }
  py::array_t<double> alt(2);
  alt.mutable_at(0) = obs.altimeter.altitude_m;
  alt.mutable_at(1) = obs.altimeter.vz_mps;
  d["altimeter"] = alt;
  d["altimeter_valid"] = obs.altimeter.valid;
  d["t"] = obs.t_s;
  return d;
}

py::dict state_dict(const Truth& truth) {
  py::dict d;
  d["r_m"] = vec3_array(truth.r_m);
  d["v_mps"] = vec3_array(truth.v_mps);
  d["m_kg"] = truth.m_kg;
  d["gravity_mps2"] = vec3_array(truth.gravity_mps2);
  return d;
}

namespace {
void frame_from(const py::handle& obj, double t_s, CameraFrame& out) {
  py::array_t<float, py::array::c_style | py::array::forcecast> a;
  try {
    a = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(obj);
  } catch (const py::error_already_set&) {}
  if (!a || a.ndim() != 2 || a.shape(0) != a.shape(1) || a.shape(0) == 0) {
    throw InputError("obs.frame: expected a square image (shape (S, S), float32), got " +
                     std::string(py::repr(obj.attr("__class__"))) +
                     (a ? " of shape " + std::string(py::repr(py::tuple(a.attr("shape")))) : std::string()));
  }
  out.size = static_cast<int>(a.shape(0));
  out.pixels.assign(a.data(), a.data() + a.size());
  out.t_s = t_s;  // the camera exposes at the step's time (CameraSensor)
}
}  // namespace

Observation observation_from(const py::handle& obj, const py::handle& info) {
  const py::dict d = as_dict(obj, "obs");
  Observation o;
  o.t_s = double_from(item(d, "t", "obs"), "obs.t");
  if (!std::isfinite(o.t_s)) throw InputError("obs.t: must be finite, got " + std::to_string(o.t_s));
  py::array_t<double, py::array::c_style | py::array::forcecast> alt;
  try {
    alt = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(item(d, "altimeter", "obs"));
  } catch (const py::error_already_set&) {}
  if (!alt || alt.ndim() != 1 || alt.shape(0) != 2)
    throw InputError("obs.altimeter: expected [altitude_m, vz_mps] (shape (2,))");
  o.altimeter.altitude_m = alt.at(0);
  o.altimeter.vz_mps = alt.at(1);
  o.altimeter.valid = py::bool_(item(d, "altimeter_valid", "obs")).cast<bool>();
  if (d.contains("frame") && !d["frame"].is_none()) frame_from(d["frame"], o.t_s, o.camera);
  if (d.contains("sun_dir")) o.camera.sun_dir = vec3_from(d["sun_dir"], "obs.sun_dir");
  if (!info.is_none()) {
    const py::dict st = as_dict(item(as_dict(info, "info"), "state", "info"), "info.state");
    o.truth.r_m = vec3_from(item(st, "r_m", "info.state"), "info.state.r_m");
    o.truth.v_mps = vec3_from(item(st, "v_mps", "info.state"), "info.state.v_mps");
    o.truth.m_kg = double_from(item(st, "m_kg", "info.state"), "info.state.m_kg");
    o.truth.gravity_mps2 = vec3_from(item(st, "gravity_mps2", "info.state"), "info.state.gravity_mps2");
  }
  return o;
}

py::dict record_dict(const EpisodeRecord& r) {
  py::dict d;
  d["episode"] = r.scenario.id;
  d["crossed"] = r.crossed;
  d["r_f_m"] = vec3_array(r.r_f_m);
  d["v_f_mps"] = vec3_array(r.v_f_mps);
  d["pos_err_m"] = r.pos_err_m;
  d["vel_err_mps"] = r.vel_err_mps;
  d["fuel_kg"] = r.fuel_kg;
  d["tf_s"] = r.tf_s;
  d["success"] = r.success;
  d["violations"] = violation_names(r.violations);
  d["total_reward"] = r.total_reward;
  d["steps"] = r.steps;
  return d;
}

py::dict step_info_dict(const StepInfo& info) {
  py::dict d;
  d["thrust_n"] = vec3_array(info.thrust_n);
  d["saturated"] = info.saturated;
  py::dict terms;
  terms["velocity"] = info.reward_terms.velocity;
  terms["thrust"] = info.reward_terms.thrust;
  terms["constant"] = info.reward_terms.constant;
  terms["terminal"] = info.reward_terms.terminal;
  d["reward_terms"] = terms;
  d["violations"] = violation_names(info.violations);
  return d;
}

py::dict optimal_dict(const OptimalTrajectory& t, double exhaust_velocity_mps) {
  py::dict d;
  d["status"] = optimal_status_name(t.status);
  d["message"] = t.message;
  d["fuel_kg"] = t.ok() ? t.fuel_kg : std::numeric_limits<double>::quiet_NaN();
  d["tf_s"] = t.tf_s;
  const auto nodes = static_cast<py::ssize_t>(t.r_m.size());
  py::array_t<double> r({nodes, py::ssize_t{3}}), v({nodes, py::ssize_t{3}}), m(nodes);
  for (py::ssize_t k = 0; k < nodes; ++k) {
    for (int i = 0; i < 3; ++i) {
      r.mutable_at(k, i) = t.r_m[static_cast<size_t>(k)][i];
      v.mutable_at(k, i) = t.v_mps[static_cast<size_t>(k)][i];
    }
    m.mutable_at(k) = t.m_kg[static_cast<size_t>(k)];
  }
  const auto intervals = static_cast<py::ssize_t>(t.accel_mps2.size());
  py::array_t<double> thrust({intervals, py::ssize_t{3}});
  for (py::ssize_t k = 0; k < intervals; ++k) {
    const Vec3 f = t.thrust_n(static_cast<int>(k), exhaust_velocity_mps);
    for (int i = 0; i < 3; ++i) thrust.mutable_at(k, i) = f[i];
  }
  d["r_m"] = r;
  d["v_mps"] = v;
  d["m_kg"] = m;
  d["thrust_n"] = thrust;
  return d;
}

py::dict space(const py::tuple& shape, const char* dtype, const py::object& low, const py::object& high) {
  py::dict d;
  d["shape"] = shape;
  d["dtype"] = dtype;
  d["low"] = low;
  d["high"] = high;
  return d;
}

namespace {
py::tuple shape_of(int batch, std::initializer_list<py::ssize_t> dims) {
  py::list l;
  if (batch > 0) l.append(batch);
  for (const py::ssize_t d : dims) l.append(d);
  return py::tuple(l);
}
}  // namespace

py::dict observation_space(const Config& config, int batch) {
  const double inf = std::numeric_limits<double>::infinity();
  py::dict d;
  if (config.camera.enabled) {
    const py::ssize_t s = config.camera.size;
    d["frame"] = space(shape_of(batch, {s, s}), "float32", py::float_(0.0), py::float_(1.0));
    d["sun_dir"] = space(shape_of(batch, {3}), "float64", py::float_(-1.0), py::float_(1.0));
  }
  d["altimeter"] = space(shape_of(batch, {2}), "float64", py::float_(-inf), py::float_(inf));
  d["altimeter_valid"] = space(shape_of(batch, {}), "bool", py::bool_(false), py::bool_(true));
  d["t"] = space(shape_of(batch, {}), "float64", py::float_(0.0), py::float_(config.episode.max_time_s));
  return d;
}

py::dict action_space(const Config& config, int batch) {
  // A thrust command [N, target frame]; the engine saturates its norm at Tmax.
  return space(shape_of(batch, {3}), "float64", py::float_(-config.vehicle.tmax_n), py::float_(config.vehicle.tmax_n));
}

}  // namespace pinpoint::python
