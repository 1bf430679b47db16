// The shadow decorator: the inner law's commands are flown, the shadow's are only kept,
// one per step; both see every observation and every reset. Over a real episode a shadow
// of the flown law itself repeats the flown commands bit for bit (it saw the same states),
// and another law's differ.
#include "sim/shadow_guidance.hpp"

#include <gtest/gtest.h>

#include "sim/monte_carlo.hpp"
#include "sim/results_io.hpp"
#include "sim/zemzev.hpp"

using namespace pinpoint;

namespace {
struct Counting final : Guidance {
  int* resets;
  double scale;
  Counting(int* r, double s) : resets(r), scale(s) {}
  void reset(const Scenario&) override { ++*resets; }
  Vec3 command_n(const Observation& obs) override { return Vec3(scale * obs.t_s, 0.0, 0.0); }
};
Observation at(double t) {
  Observation o;
  o.t_s = t;
  return o;
}
}  // namespace

TEST(ShadowGuidance, FliesTheInnerLawAndKeepsTheShadowsCommands) {
  int inner_resets = 0, shadow_resets = 0;
  ShadowGuidance g(std::make_unique<Counting>(&inner_resets, 1.0), std::make_unique<Counting>(&shadow_resets, 2.0));
  g.reset(Scenario{});
  EXPECT_EQ(g.command_n(at(0.2)), Vec3(0.2, 0.0, 0.0));
  EXPECT_EQ(g.command_n(at(0.4)), Vec3(0.4, 0.0, 0.0));
  ASSERT_EQ(g.commands().size(), 2u);
  EXPECT_EQ(g.commands()[1].t_s, 0.4);
  EXPECT_EQ(g.commands()[1].command_n, Vec3(0.8, 0.0, 0.0));
  g.reset(Scenario{});
  EXPECT_EQ(inner_resets, 2);
  EXPECT_EQ(shadow_resets, 2);
  EXPECT_TRUE(g.commands().empty());
}

TEST(ShadowGuidance, AShadowOfTheFlownLawRepeatsItsCommandsOverAnEpisode) {
  Config c;
  c.altimeter.alt_sigma_m = 2.0;
  const Scenario s = sample_scenarios(c, 5, 1).front();
  Environment env(c, flat_surface(c), default_sensors(c));
  const ZemZevParams lean = zemzev_law_params(c, "zemzev-lean");
  ShadowGuidance same(std::make_unique<ZemZevGuidance>(lean), std::make_unique<ZemZevGuidance>(lean));
  std::vector<TrajectoryRow> rows;
  fly_episode(env, same, s, episode_noise_seed(5, s.id), &rows);
  ASSERT_GT(same.commands().size(), 100u);
  ASSERT_EQ(same.commands().size() + 1, rows.size());  // the trajectory's last row is the terminal state
  for (size_t k = 0; k < same.commands().size(); ++k) {
    EXPECT_EQ(same.commands()[k].t_s, rows[k].t_s);
    EXPECT_EQ(same.commands()[k].command_n, rows[k].thrust_cmd_n) << "step " << k;
  }
  ShadowGuidance other(std::make_unique<ZemZevGuidance>(lean),
                       std::make_unique<ZemZevGuidance>(zemzev_law_params(c, "zemzev-lean-hold")));
  std::vector<TrajectoryRow> rows2;
  fly_episode(env, other, s, episode_noise_seed(5, s.id), &rows2);
  EXPECT_EQ(trajectory_csv(rows), trajectory_csv(rows2));  // the shadow is not flown
  const size_t last = other.commands().size() - 1;
  EXPECT_NE(other.commands()[last].command_n, rows2[last].thrust_cmd_n);  // the hold law aims 5 m up
}
