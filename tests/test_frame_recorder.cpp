// The frame recorder: the inner law sees every observation and its commands pass through;
// the frames shown are kept in order, steps without a frame add none, reset clears them.
#include "sim/frame_recorder.hpp"

#include <gtest/gtest.h>

using namespace pinpoint;

namespace {
struct Counting final : Guidance {
  int* resets;
  int* steps;
  Counting(int* r, int* s) : resets(r), steps(s) {}
  void reset(const Scenario&) override { ++*resets; }
  Vec3 command_n(const Observation& obs) override {
    ++*steps;
    return Vec3(obs.t_s, 0.0, 0.0);
  }
};
Observation with_frame(double t, int size) {
  Observation o;
  o.t_s = t;
  o.camera.size = size;
  o.camera.pixels.assign(static_cast<size_t>(size) * size, static_cast<float>(t));
  o.camera.t_s = t;
  return o;
}
}  // namespace

TEST(FrameRecorder, KeepsTheFramesShownInOrderAndPassesCommandsThrough) {
  int resets = 0, steps = 0;
  FrameRecorder rec(std::make_unique<Counting>(&resets, &steps));
  rec.reset(Scenario{});
  EXPECT_EQ(rec.command_n(with_frame(0.2, 4)), Vec3(0.2, 0.0, 0.0));
  EXPECT_EQ(rec.command_n(with_frame(0.4, 0)), Vec3(0.4, 0.0, 0.0));  // no camera: no frame
  EXPECT_EQ(rec.command_n(with_frame(0.6, 4)), Vec3(0.6, 0.0, 0.0));
  EXPECT_EQ(steps, 3);
  ASSERT_EQ(rec.frames().size(), 2u);
  EXPECT_EQ(rec.frames()[0].t_s, 0.2);
  EXPECT_EQ(rec.frames()[1].pixels[15], 0.6f);
  rec.reset(Scenario{});
  EXPECT_EQ(resets, 2);
  EXPECT_TRUE(rec.frames().empty());
}
