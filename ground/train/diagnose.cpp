#include "ground/train/diagnose.hpp"

#include <sstream>

#include "ground/train/trainer.hpp"
#include "common/error.hpp"
#include "common/format.hpp"

namespace pinpoint::train {

AuxProfile aux_profile(const Checkpoint& ck, const std::string& source,
                       const std::function<EnvironmentFactory(const Config&)>& make_factory, int episodes,
                       int threads) {
  const Config config = parse_config(ck.config_toml, source + " (config)");
  const std::unique_ptr<Agent> agent = restore_agent(ck, source);
  if (!agent->has_aux()) {
    throw InputError(source + ": the checkpoint has no auxiliary state head (train.aux_coef = 0)");
  }
  Collector col(config, make_factory(config), agent->mode(), threads);
  const Collection c = col.collect(*agent, ck.seed, kEvalFamily, 0, episodes, true);
  AuxProfile p;
  p.aux = c.aux;
  p.failure_head = agent->aux.out() == ppo::kAuxTargets;
  p.episodes = static_cast<int>(c.episodes.size());
  const EpisodeStats st = episode_stats(c.episodes);  // as the trainer's eval.csv sums them
  p.pos_mean_m = st.pos_mean;
  p.vel_mean_mps = st.vel_mean;
  return p;
}

std::string aux_profile_csv(const AuxProfile& p) { return aux_bins_csv(p.aux); }

std::string failure_id_csv(const AuxProfile& p) {
  std::ostringstream os;
  os << "t_lo_s,t_hi_s,steps,axis_accuracy,factor_abs_err_mean\n";
  const FailureId& f = p.aux.failure;
  for (int k = 0; k < kFailureIdBins; ++k) {
    if (f.n[k] <= 0) continue;
    os << format_double(kFailureIdStartS[k]) << ','
       << (k + 1 < kFailureIdBins ? format_double(kFailureIdStartS[k + 1]) : "inf") << ',' << static_cast<long>(f.n[k])
       << ',' << format_double(f.axis_right[k] / f.n[k]) << ',' << format_double(f.factor_abs_err[k] / f.n[k]) << '\n';
  }
  return os.str();
}

}  // namespace pinpoint::train
