// ground/train/diagnose.hpp - what the auxiliary state head of a training checkpoint
// reads from the frames: its r, v errors against the truth per 100 m of height above the
// target, over deterministic flights of the run's own evaluation episodes (the policy
// mean, the trainer's float network; collector.hpp AuxBands). This is the measure of how
// well the image encoder localises the lander, which the learned guidance cannot beat.
#pragma once

#include <functional>
#include <string>

#include "ground/train/checkpoint.hpp"
#include "ground/train/collector.hpp"

namespace pinpoint::train {

struct AuxProfile {
  AuxBands aux;
  bool failure_head = false;  // the head also regresses the failure (aux.failure is filled)
  int episodes = 0;
  double pos_mean_m = 0.0, vel_mean_mps = 0.0;  // the flights' terminal errors
};

// InputError naming `source` when the checkpoint has no auxiliary head.
AuxProfile aux_profile(const Checkpoint& ck, const std::string& source,
                       const std::function<EnvironmentFactory(const Config&)>& make_factory, int episodes, int threads);

// CSV: z_lo_m,z_hi_m,steps,pos_rmse_m,vel_rmse_mps (one row per non-empty bin).
std::string aux_profile_csv(const AuxProfile& p);
// CSV: t_lo_s,t_hi_s,steps,axis_accuracy,factor_abs_err_mean (the failure read-out against
// the time since the start, over the episodes with a failure; one row per non-empty bin).
std::string failure_id_csv(const AuxProfile& p);

}  // namespace pinpoint::train
