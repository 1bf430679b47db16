#include "sim/scenario.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

#include "common/csv.hpp"
#include "common/error.hpp"
#include "common/format.hpp"

namespace pinpoint {

const char* const kScenarioHeader = "id,x,y,z,vx,vy,vz,g_scale,m0_scale,failure_axis,failure_factor";

Scenario sample_scenario(const Config& c, Rng& rng, int64_t id) {
  Scenario s;
  s.id = id;
  for (int i = 0; i < 3; ++i) s.r0_m[i] = rng.uniform(c.initial.r_min_m[i], c.initial.r_max_m[i]);
  for (int i = 0; i < 3; ++i) s.v0_mps[i] = rng.uniform(c.initial.v_min_mps[i], c.initial.v_max_mps[i]);
  s.g_scale = rng.uniform(1.0 - c.dispersion.gravity_frac, 1.0 + c.dispersion.gravity_frac);
  s.m0_scale = rng.uniform(1.0 - c.dispersion.mass_frac, 1.0 + c.dispersion.mass_frac);
  // Draw all four failure numbers every time, so the stream does not depend on the outcome.
  const double u_fail = rng.uniform();
  const auto axis = static_cast<int>(rng.uniform_index(3));
  const double factor = rng.uniform(c.dispersion.failure_factor_min, c.dispersion.failure_factor_max);
  if (u_fail < c.dispersion.failure_probability) {
    s.failure_axis = axis;
    s.failure_factor = factor;
  }
  return s;
}

std::vector<Scenario> sample_scenarios(const Config& config, uint64_t seed, int64_t count) {
  std::vector<Scenario> out;
  out.reserve(static_cast<size_t>(count));
  for (int64_t i = 0; i < count; ++i) out.push_back(batch_scenario(config, seed, i));
  return out;
}

Scenario batch_scenario(const Config& config, uint64_t seed, int64_t index) {
  Rng rng(derive_seed(seed, static_cast<uint64_t>(index)));
  return sample_scenario(config, rng, index);
}

void validate_scenario(const Scenario& s, const std::string& where) {
  auto bad = [&](const char* field, double v, const char* why) {
    throw InputError(where + ": field '" + field + "' = " + format_double(v) + " " + why);
  };
  for (int i = 0; i < 3; ++i) {
    static const char* rn[] = {"x", "y", "z"};
    static const char* vn[] = {"vx", "vy", "vz"};
    if (!std::isfinite(s.r0_m[i])) bad(rn[i], s.r0_m[i], "is not finite");
    if (!std::isfinite(s.v0_mps[i])) bad(vn[i], s.v0_mps[i], "is not finite");
  }
  if (!(s.r0_m.z() > 0.0)) bad("z", s.r0_m.z(), "must be above the target (> 0)");
  // Physical bounds (the configuration's own ranges of initial.r_*_m and v_*_mps): within
  // 1000 km of the target, below 10 km/s. (The environment itself may start an episode
  // close to the ground; a scenario file describes a descent: read_scenarios_csv also
  // requires z >= 1 m.)
  static const char* rn[] = {"x", "y", "z"};
  static const char* vn[] = {"vx", "vy", "vz"};
  for (int i = 0; i < 3; ++i) {
    if (std::abs(s.r0_m[i]) > kScenarioMaxPosM) bad(rn[i], s.r0_m[i], "is out of physical bounds (|value| <= 1e6 m)");
    if (std::abs(s.v0_mps[i]) > kScenarioMaxSpeedMps) {
      bad(vn[i], s.v0_mps[i], "is out of physical bounds (|value| <= 1e4 m/s)");
    }
  }
  if (s.id < 0) bad("id", static_cast<double>(s.id), "must be >= 0");
  if (!(s.g_scale > 0.0 && s.g_scale < 10.0)) bad("g_scale", s.g_scale, "must be in (0, 10)");
  if (!(s.m0_scale > 0.0 && s.m0_scale < 10.0)) bad("m0_scale", s.m0_scale, "must be in (0, 10)");
  if (s.failure_axis < -1 || s.failure_axis > 2) bad("failure_axis", s.failure_axis, "must be -1 (none), 0, 1 or 2");
  if (!(s.failure_factor >= 0.0 && s.failure_factor <= 1.0))
    bad("failure_factor", s.failure_factor, "must be in [0, 1]");
}

std::string scenario_csv_fields(const Scenario& s) {
  std::ostringstream os;
  os << s.id;
  for (int i = 0; i < 3; ++i) os << ',' << format_double(s.r0_m[i]);
  for (int i = 0; i < 3; ++i) os << ',' << format_double(s.v0_mps[i]);
  os << ',' << format_double(s.g_scale) << ',' << format_double(s.m0_scale) << ',' << s.failure_axis << ','
     << format_double(s.failure_factor);
  return os.str();
}

std::vector<Scenario> read_scenarios_csv(const std::string& path) {
  check_readable_file(path, "a scenario file");
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open scenario file");
  std::string line;
  const std::vector<std::string> header = split_csv_line(kScenarioHeader);
  if (!std::getline(in, line))
    throw InputError(path + ":1: empty file, expected the header '" + std::string(kScenarioHeader) + "'");
  if (split_csv_line(line) != header) throw InputError(path + ":1: " + header_problem(line, kScenarioHeader));
  std::vector<Scenario> out;
  std::set<int64_t> ids;
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::vector<std::string> f = split_csv_line(line);
    const std::string at = path + ":" + std::to_string(line_no);
    if (f.size() != header.size()) {
      throw InputError(at + ": " + std::to_string(f.size()) + " columns, expected " + std::to_string(header.size()) +
                       " (" + kScenarioHeader + ")");
    }
    double v[11];
    for (size_t i = 0; i < header.size(); ++i) v[i] = parse_csv_number(f[i], at, header[i]);
    Scenario s;
    if (v[0] != std::floor(v[0]))
      throw InputError(at + ": column 'id' value '" + excerpt(f[0]) + "' is not an integer");
    if (v[0] < 0.0) throw InputError(at + ": column 'id' value '" + excerpt(f[0]) + "' must be >= 0");
    // Ids are exact integers: a value beyond 2^53 has lost digits in the double already,
    // and one beyond 2^63 would not fit the 64-bit id at all.
    if (v[0] > 9007199254740992.0) {
      throw InputError(at + ": column 'id' value '" + excerpt(f[0]) + "' does not fit (ids are integers 0 .. 2^53)");
    }
    if (v[9] != std::floor(v[9]))
      throw InputError(at + ": column 'failure_axis' value '" + f[9] + "' is not an integer");
    s.id = static_cast<int64_t>(v[0]);
    s.r0_m = Vec3(v[1], v[2], v[3]);
    s.v0_mps = Vec3(v[4], v[5], v[6]);
    s.g_scale = v[7];
    s.m0_scale = v[8];
    s.failure_axis = static_cast<int>(v[9]);
    s.failure_factor = v[10];
    validate_scenario(s, at);
    if (s.r0_m.z() < kScenarioMinAltitudeM) {
      throw InputError(at + ": field 'z' = " + format_double(s.r0_m.z()) +
                       " is out of physical bounds (z >= 1 m above the target for a descent)");
    }
    if (!ids.insert(s.id).second)
      throw InputError(at + ": column 'id' value '" + f[0] + "' is a duplicate (ids must be unique)");
    out.push_back(s);
  }
  if (out.empty()) throw InputError(path + ": no scenario rows after the header");
  return out;
}

}  // namespace pinpoint
