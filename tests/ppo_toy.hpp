// tests/ppo_toy.hpp - a toy task for the PPO updater tests and benchmark: random
// images, reward -|a - a*|^2 per step for a fixed target action a*; rollouts through
// the real policy (one batched step per time step, hidden state carried and stored).
#pragma once

#include <vector>

#include "ground/nn/init.hpp"
#include "ground/ppo/ppo.hpp"

namespace pinpoint::ppo::test {

struct Toy {
  nn::PolicyNet<float> policy;
  DiagGaussian<float> head{3, -1.0};
  nn::Mlp<float> critic{{5, 60, 17, 5, 1}, "critic"};
  float target[3] = {0.5f, -0.3f, 0.2f};

  explicit Toy(std::uint64_t seed) {
    Rng rng(seed);
    nn::init_policy(policy, rng);
    nn::init_mlp(critic, rng, 1.4142135623730951, 1.0);
  }

  // Episodes of `steps` steps; returns the mean distance of the policy mean to a*.
  double rollout(RolloutStorage& r, int episodes, int steps, Rng& rng) {
    constexpr int P = nn::PolicyNet<float>::kPixels;
    constexpr int H = nn::PolicyNet<float>::kHidden;
    nn::Mat<float> img(P, episodes), vec(2, episodes), cin(5, episodes), h(H, episodes),
        keep = nn::Mat<float>::Ones(1, episodes), a, lp;
    h.setZero();
    std::vector<nn::Mat<float>> hs;
    double dist = 0.0;
    std::vector<std::vector<StepRecord>> recs(episodes);
    // Collect all steps first (storage wants episodes contiguous).
    std::vector<nn::Mat<float>> imgs, vecs, cins, hprev, acts, lps, vals;
    for (int t = 0; t < steps; ++t) {
      for (Eigen::Index i = 0; i < img.size(); ++i) img.data()[i] = static_cast<float>(rng.normal());
      for (int e = 0; e < episodes; ++e) {
        vec(0, e) = static_cast<float>(1.0 - 2.0 * t / steps);
        vec(1, e) = static_cast<float>(rng.normal());
        for (int i = 0; i < 5; ++i) cin(i, e) = i == 0 ? vec(0, e) : 0.0f;
      }
      const nn::Mat<float> mu = policy.forward(img, vec, h, keep, 1, episodes);
      head.sample(mu, rng, a);
      head.log_prob(mu, a, lp);
      const nn::Mat<float> v = critic.forward(cin);
      for (int e = 0; e < episodes; ++e) {
        double d2 = 0.0;
        for (int i = 0; i < 3; ++i) d2 += (mu(i, e) - target[i]) * (mu(i, e) - target[i]);
        dist += std::sqrt(d2);
      }
      imgs.push_back(img);
      vecs.push_back(vec);
      cins.push_back(cin);
      hprev.push_back(h);
      acts.push_back(a);
      lps.push_back(lp);
      vals.push_back(v);
      h = policy.hidden();
    }
    for (int e = 0; e < episodes; ++e) {
      r.begin_episode();
      for (int t = 0; t < steps; ++t) {
        double rew = 0.0;
        for (int i = 0; i < 3; ++i) {
          rew -= (acts[t](i, e) - target[i]) * (acts[t](i, e) - target[i]);
        }
        r.add_step(StepRecord{imgs[t].col(e).data(), vecs[t].col(e).data(), cins[t].col(e).data(),
                              hprev[t].col(e).data(), acts[t].col(e).data(), lps[t](0, e), vals[t](0, e),
                              static_cast<float>(rew), 0.0f});
      }
      r.end_episode(true, 0.0f);
    }
    return dist / (episodes * steps);
  }
};

}  // namespace pinpoint::ppo::test
