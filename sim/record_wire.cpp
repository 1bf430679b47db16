#include "sim/record_wire.hpp"

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <type_traits>

namespace pinpoint {

namespace {
#if defined(__GLIBCXX__) && defined(__LP64__)
// A field added to EpisodeRecord or Scenario must be added to put()/get() below.
static_assert(sizeof(Scenario) == 88 && sizeof(EpisodeRecord) == 256, "EpisodeRecord changed: update record_wire");
#endif

struct Out {
  std::string& b;
  template <class T>
  void pod(const T& v) {
    static_assert(std::is_trivially_copyable<T>::value, "bits only");
    b.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void vec(const Vec3& v) {
    for (int i = 0; i < 3; ++i) pod(v[i]);
  }
  void str(const std::string& s) {
    pod(static_cast<std::uint64_t>(s.size()));
    b.append(s);
  }
};

struct In {
  const std::string& b;
  std::size_t pos = 0;
  void need(std::size_t n) const {
    if (n > b.size() - pos) throw std::runtime_error("record_wire: truncated record bytes");
  }
  template <class T>
  void pod(T& v) {
    need(sizeof v);
    std::memcpy(&v, b.data() + pos, sizeof v);
    pos += sizeof v;
  }
  void vec(Vec3& v) {
    for (int i = 0; i < 3; ++i) pod(v[i]);
  }
  void str(std::string& s) {
    std::uint64_t n = 0;
    pod(n);
    need(n);
    s.assign(b, pos, n);
    pos += n;
  }
};

// One walk over the fields for both directions.
template <class Io, class Record>
void fields(Io& io, Record& r) {
  io.pod(r.scenario.id);
  io.vec(r.scenario.r0_m);
  io.vec(r.scenario.v0_mps);
  io.pod(r.scenario.g_scale);
  io.pod(r.scenario.m0_scale);
  io.pod(r.scenario.failure_axis);
  io.pod(r.scenario.failure_factor);
  io.pod(r.crossed);
  io.vec(r.r_f_m);
  io.vec(r.v_f_mps);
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
}
}  // namespace

std::string pack_records(const std::vector<EpisodeRecord>& records) {
  std::string bytes;
  Out o{bytes};
  o.pod(static_cast<std::uint64_t>(records.size()));
  for (const EpisodeRecord& r : records) fields(o, r);
  return bytes;
}

void unpack_records(const std::string& bytes, std::vector<EpisodeRecord>& out) {
  In in{bytes};
  std::uint64_t n = 0;
  in.pod(n);
  for (std::uint64_t i = 0; i < n; ++i) {
    EpisodeRecord r;
    fields(in, r);
    out.push_back(std::move(r));
  }
  if (in.pos != bytes.size()) throw std::runtime_error("record_wire: trailing bytes after the records");
}

std::vector<EpisodeRecord> gather_records(Processes& processes, const std::vector<EpisodeRecord>& mine) {
  if (processes.size() == 1) return mine;
  std::vector<EpisodeRecord> all;
  for (const std::string& piece : processes.all_gather(pack_records(mine))) unpack_records(piece, all);
  return all;
}

}  // namespace pinpoint
