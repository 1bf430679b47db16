#include "sim/record_wire.hpp"

#include <cstdint>
#include <stdexcept>
#include <type_traits>

#include "common/wire_bytes.hpp"

namespace pinpoint {

namespace {
#if defined(__GLIBCXX__) && defined(__LP64__)
// A field added to EpisodeRecord or Scenario must be added to put()/get() below.
static_assert(sizeof(Scenario) == 88 && sizeof(EpisodeRecord) == 320, "EpisodeRecord changed: update record_wire");
#endif

// The record's Vec3 fields, component by component, in both directions.
void vec(WireWriter& o, const Vec3& v) {
  for (int i = 0; i < 3; ++i) o.pod(v[i]);
}
void vec(WireReader& in, Vec3& v) {
  for (int i = 0; i < 3; ++i) in.pod(v[i]);
}

// One walk over the fields for both directions.
template <class Io, class Record>
void fields(Io& io, Record& r) {
  io.pod(r.scenario.id);
  vec(io, r.scenario.r0_m);
  vec(io, r.scenario.v0_mps);
  io.pod(r.scenario.g_scale);
  io.pod(r.scenario.m0_scale);
  io.pod(r.scenario.failure_axis);
  io.pod(r.scenario.failure_factor);
  io.pod(r.crossed);
  vec(io, r.r_f_m);
  vec(io, r.v_f_mps);
  io.pod(r.pos_err_m);
  io.pod(r.vel_err_mps);
  io.pod(r.fuel_kg);
  io.pod(r.tf_s);
  io.pod(r.success);
  io.pod(r.violations);
  io.pod(r.total_reward);
  io.pod(r.steps);
  io.pod(r.fuel_opt_kg);
  io.str(r.optimal_status);
  io.pod(r.nav_pos_err_m);
  io.pod(r.nav_vel_err_mps);
  io.pod(r.est_pos_err_m);
  io.pod(r.est_vel_err_mps);
  io.pod(r.monitored);
  io.pod(r.switch_step);
  io.str(r.switch_reason);
}
}  // namespace

std::string pack_records(const std::vector<EpisodeRecord>& records) {
  std::string bytes;
  WireWriter o{bytes};
  o.pod(static_cast<std::uint64_t>(records.size()));
  for (const EpisodeRecord& r : records) fields(o, r);
  return bytes;
}

void unpack_records(const std::string& bytes, std::vector<EpisodeRecord>& out) {
  WireReader in(bytes, "record_wire: truncated record bytes");
  std::uint64_t n = 0;
  in.pod(n);
  for (std::uint64_t i = 0; i < n; ++i) {
    EpisodeRecord r;
    fields(in, r);
    out.push_back(std::move(r));
  }
  if (!in.at_end()) throw std::runtime_error("record_wire: trailing bytes after the records");
}

std::vector<EpisodeRecord> gather_records(Processes& processes, const std::vector<EpisodeRecord>& mine) {
  if (processes.size() == 1) return mine;
  std::vector<EpisodeRecord> all;
  for (const std::string& piece : processes.all_gather(pack_records(mine))) unpack_records(piece, all);
  return all;
}

}  // namespace pinpoint
