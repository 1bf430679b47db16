// The rig: the real flight_computer process over the framed link. Outcomes match the
// in-process run bit for bit; every injected fault is flagged and never crashes or hangs
// either side.
#include "bridge/hil/hil_guidance.hpp"

#include <gtest/gtest.h>

#include "bridge/flight_config.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "bridge/flight_policy.hpp"
#include "common/error.hpp"
#include "nav/flight_map.hpp"
#include "sim/monte_carlo.hpp"
#include "sim/results_io.hpp"
#include "sim/world.hpp"
#include "small_world_config.hpp"

using namespace pinpoint;
namespace lk = flight::link;

namespace {
// A small world with terrain and camera, so that the policy really runs on frames (a
// missing frame would only ever exercise the safe response).
Config test_config() {
  Config c = test_support::small_world_config();
  c.episode.max_time_s = 30.0;  // 150 steps: enough for every fault schedule below
  return c;
}

EnvironmentFactory env_factory(const Config& c) {
  static const std::shared_ptr<const World> world = make_world(c);
  return environment_factory(world);
}

HilOptions options(const std::string& arith, LinkFault fault = LinkFault::kNone,
                   LinkMedium medium = LinkMedium::kPipe) {
  HilOptions h;
  h.process.argv = {PINPOINT_FLIGHT_COMPUTER, "--arith", arith, "--deadline-ms", "150"};
  // The world's flight configuration, as `pinpoint hil` passes it: the network's
  // acceleration residual uses the vehicle model (a later option of the same name wins).
  const Config c = test_config();
  for (const std::string& w : flight_computer_args(flight_config(c), c.camera.size)) h.process.argv.push_back(w);
  h.process.medium = medium;
  h.deadline = std::chrono::milliseconds(50);
  h.fault = {fault, 10, 40, fault == LinkFault::kDelay ? 20 : 0};  // a delay inside the 50 ms deadline
  return h;
}

struct RigRun {
  std::vector<EpisodeRecord> records;
  std::vector<LinkEpisodeStats> link;
};

RigRun run(const HilOptions& h, const std::vector<Scenario>& scenarios, int threads = 1) {
  const Config c = test_config();
  auto sink = std::make_shared<LinkStatsSink>();
  BatchOptions bo;
  bo.threads = threads;
  RigRun r;
  r.records = run_batch(
      scenarios, 5, env_factory(c), [h, sink]() { return std::make_unique<HilGuidance>(h, sink); }, bo);
  r.link = sink->sorted();
  return r;
}

uint32_t link_bits(const RigRun& r) {
  uint32_t b = 0;
  for (const auto& e : r.link) b |= e.link_bits;
  return b;
}
uint32_t status_bits(const RigRun& r) {
  uint32_t b = 0;
  for (const auto& e : r.link) b |= e.status_bits;
  return b;
}
void expect_no_crash(const RigRun& r) {
  for (const auto& e : r.link) EXPECT_FALSE(e.fc_crashed) << "episode " << e.id;
  for (const auto& rec : r.records) EXPECT_GT(rec.steps, 0);
}
}  // namespace

TEST(Hil, MatchesTheInProcessRunBitForBit) {
  const Config c = test_config();
  const auto scenarios = sample_scenarios(c, 5, 3);
  for (const char* arith : {"float", "fixed"}) {
    const FlightArith a = parse_flight_arith(arith);
    auto local = run_batch(scenarios, 5, env_factory(c), [a, fc = flight_config(c)]() {
      return std::make_unique<FlightPolicyGuidance>(a, nullptr, fc);
    });
    // The in-process flight reports the network's state-estimate error; the rig's link does
    // not carry the estimate (docs/icd.md), so it is compared on everything else.
    for (EpisodeRecord& r : local) {
      EXPECT_TRUE(std::isfinite(r.est_pos_err_m)) << r.scenario.id;
      r.est_pos_err_m = r.est_vel_err_mps = std::nan("");
    }
    const RigRun rig = run(options(arith), scenarios, 2);
    EXPECT_EQ(episodes_csv(local), episodes_csv(rig.records)) << arith;
    for (const auto& e : rig.link) {
      EXPECT_TRUE(e.status_bits & flight::kStatusInferred) << "the network never ran";
      EXPECT_EQ(e.lost, 0) << arith;
      EXPECT_EQ(e.replies, e.steps);
      EXPECT_EQ(e.link_bits, 0u);
      EXPECT_FALSE(e.latency_us.empty());
    }
  }
}

// With the runtime monitor on both sides the rig's records are the in-process run's, the
// fallback's switch (step and reason, carried by the command's status and reasons words)
// included. The monitor's vehicle model is made too heavy for the engine, so that it trips
// (reach, or climb in these small-world descents) and the switch has to cross the link.
TEST(Hil, MonitoredRunMatchesTheInProcessRunSwitchIncluded) {
  const Config c = test_config();
  const auto scenarios = sample_scenarios(c, 5, 2);
  flight::FlightConfig fc = flight_config(c);
  fc.monitor.enabled = true;
  fc.monitor.wet_mass_kg = 1.0e5f;
  auto local = run_batch(scenarios, 5, env_factory(c),
                         [fc]() { return std::make_unique<FlightPolicyGuidance>(FlightArith::kFloat, nullptr, fc); });
  for (EpisodeRecord& r : local) {
    EXPECT_TRUE(r.monitored);
    EXPECT_GT(r.switch_step, 0) << r.scenario.id;
    EXPECT_FALSE(r.switch_reason.empty());
    // Neither the read-out nor the monitor's navigator crosses the link.
    r.est_pos_err_m = r.est_vel_err_mps = std::nan("");
    r.nav_pos_err_m = r.nav_vel_err_mps = std::nan("");
  }
  HilOptions h = options("float");
  for (const std::string& w : flight_computer_args(fc, c.camera.size)) h.process.argv.push_back(w);
  h.monitored = true;
  const RigRun rig = run(h, scenarios);
  EXPECT_EQ(episodes_csv(local), episodes_csv(rig.records));
}

// With the terrain-relative navigation map on both sides (the computer reads the blob from
// a file, as `pinpoint hil --assurance on` gives it) the records are the in-process run's.
TEST(Hil, MonitoredRunWithTheMapMatchesTheInProcessRun) {
  const Config c = test_config();
  const auto scenarios = sample_scenarios(c, 5, 2);
  const std::shared_ptr<const flight::TrnMapBlob> map =
      nav::build_flight_map(*nav::reference_map_for(*make_world(c)), c);
  const std::string path = ::testing::TempDir() + "hil_trn_map.bin";
  {
    std::ofstream f(path, std::ios::binary);
    f.write(reinterpret_cast<const char*>(map.get()), sizeof(flight::TrnMapBlob));
  }
  flight::FlightConfig fc = flight_config(c);
  fc.monitor.enabled = true;
  auto local = run_batch(scenarios, 5, env_factory(c), [fc, map]() {
    return std::make_unique<FlightPolicyGuidance>(FlightArith::kFloat, nullptr, fc, FlightFault{}, map);
  });
  for (EpisodeRecord& r : local) {
    EXPECT_TRUE(std::isfinite(r.nav_pos_err_m)) << r.scenario.id;
    r.est_pos_err_m = r.est_vel_err_mps = std::nan("");
    r.nav_pos_err_m = r.nav_vel_err_mps = std::nan("");
  }
  HilOptions h = options("float");
  for (const std::string& w : flight_computer_args(fc, c.camera.size)) h.process.argv.push_back(w);
  h.process.argv.push_back("--map");
  h.process.argv.push_back(path);
  h.monitored = true;
  const RigRun rig = run(h, scenarios);
  EXPECT_EQ(episodes_csv(local), episodes_csv(rig.records));
  std::remove(path.c_str());
}

TEST(Hil, PseudoTerminalLinkGivesTheSameOutcome) {
  const Config c = test_config();
  const auto scenarios = sample_scenarios(c, 5, 1);
  const RigRun pipe = run(options("float"), scenarios);
  const RigRun pty = run(options("float", LinkFault::kNone, LinkMedium::kPty), scenarios);
  EXPECT_EQ(episodes_csv(pipe.records), episodes_csv(pty.records));
  EXPECT_EQ(pty.link[0].lost, 0);
}

class HilFault : public ::testing::TestWithParam<LinkFault> {};

TEST_P(HilFault, IsFlaggedAndSurvived) {
  const LinkFault f = GetParam();
  const Config c = test_config();
  const auto scenarios = sample_scenarios(c, 5, 2);
  const RigRun r = run(options("float", f), scenarios);
  expect_no_crash(r);
  ASSERT_EQ(r.link.size(), 2u);
  for (const auto& e : r.link) EXPECT_GT(e.injected, 0);
  const uint32_t lb = link_bits(r), sb = status_bits(r);
  switch (f) {
    case LinkFault::kCrc:
      EXPECT_TRUE(lb & lk::kLinkCrcError);
      EXPECT_TRUE(lb & lk::kLinkSeqGap);
      break;
    case LinkFault::kTruncate:
      EXPECT_TRUE(lb & lk::kLinkCrcError);
      break;
    case LinkFault::kDrop:
      EXPECT_TRUE(lb & lk::kLinkSeqGap);
      EXPECT_GT(r.link[0].lost, 0);
      break;
    case LinkFault::kDuplicate:
      EXPECT_TRUE(lb & lk::kLinkSeqDuplicate);
      EXPECT_GT(r.link[0].repeated, 0);
      break;
    case LinkFault::kOutOfOrder:
      EXPECT_TRUE(lb & lk::kLinkSeqOutOfOrder);
      break;
    case LinkFault::kDelay:
      EXPECT_GT(*std::max_element(r.link[0].latency_us.begin(), r.link[0].latency_us.end()), 19000.0);
      EXPECT_EQ(r.link[0].lost, 0);
      break;
    case LinkFault::kNanPayload:
      EXPECT_TRUE(sb & flight::kFaultAltNonFinite);
      break;
    case LinkFault::kGarbagePayload:
      EXPECT_TRUE(sb & (flight::kFaultAltNonFinite | flight::kFaultAltRange));
      break;
    case LinkFault::kStall:
      EXPECT_TRUE(lb & lk::kLinkTimeout);
      EXPECT_TRUE(lb & lk::kLinkSeqGap);
      break;
    case LinkFault::kKill:
      // Killed mid-descent: the episode still ends with its outcome, and the next episode
      // starts a fresh computer.
      EXPECT_TRUE(r.link[0].fc_killed);
      EXPECT_GT(r.link[0].lost, 0);
      EXPECT_GE(r.link[1].fc_restarts, 1);
      EXPECT_GT(r.link[1].replies, 0);
      break;
    case LinkFault::kNone:
      break;
  }
  // Every faulted step made the computer answer with its safe response or hold, never
  // with silence beyond what was injected.
  for (const auto& e : r.link) EXPECT_LE(e.lost, e.steps);
}

INSTANTIATE_TEST_SUITE_P(AllFaults, HilFault, ::testing::ValuesIn(all_link_faults()),
                         [](const ::testing::TestParamInfo<LinkFault>& i) { return link_fault_name(i.param); });

// A flight computer that stops reading: once the link's buffer is full a blocking write
// would hang the rig for good; the deadline applies to writes too.
TEST(FlightLink, AWriteToAComputerThatDoesNotReadEndsAtTheDeadline) {
  for (const LinkMedium medium : {LinkMedium::kPipe, LinkMedium::kPty}) {
    FlightProcessSpec spec;
    spec.argv = {"/bin/sleep", "30"};
    spec.medium = medium;
    FlightLink link(spec);
    link.start();
    const std::vector<uint8_t> block(256 * 1024, 0x55);
    const auto t0 = std::chrono::steady_clock::now();
    EXPECT_FALSE(link.send_bytes(block.data(), block.size(), t0 + std::chrono::milliseconds(100)));
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_TRUE(link.write_timed_out());
    EXPECT_LT(s, 2.0);
    EXPECT_GE(s, 0.09);
    link.kill_process();
  }
}

// One that does not even acknowledge the reset (here: exits at once) is refused with a
// message naming the program and how it ended, before any episode is flown on held
// commands.
TEST(Hil, AComputerThatNeverAnswersIsRefused) {
  HilOptions h = options("float");
  h.process.argv = {"/bin/true"};
  h.reset_timeout = std::chrono::milliseconds(500);
  const auto scenarios = sample_scenarios(test_config(), 5, 1);
  try {
    (void)run(h, scenarios);
    FAIL() << "a run against /bin/true was accepted";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("did not acknowledge the reset"), std::string::npos) << m;
    EXPECT_NE(m.find("/bin/true"), std::string::npos) << m;
    EXPECT_NE(m.find("exit status 0"), std::string::npos) << m;
  }
}

// The flight computer checks the configuration it is started with: another frame size or
// a configuration init() refuses ends it with status 2 and a message, before any frame.
TEST(FlightComputer, RefusesAConfigurationItCannotHonour) {
  const std::string out = testing::TempDir() + "fc_refusal.txt";
  const auto run_fc = [&out](const std::string& args) {
    const std::string cmd = std::string(PINPOINT_FLIGHT_COMPUTER) + " " + args + " </dev/null >" + out + " 2>&1";
    const int status = std::system(cmd.c_str());
    std::ifstream in(out);
    std::ostringstream ss;
    ss << in.rdbuf();
    return std::make_pair(WIFEXITED(status) ? WEXITSTATUS(status) : -1, ss.str());
  };
  const std::string n = std::to_string(pinpoint::flight::kImageSize);
  auto r = run_fc("--image-size " + std::to_string(2 * pinpoint::flight::kImageSize));
  EXPECT_EQ(r.first, 2);
  EXPECT_NE(r.second.find("this build takes " + n + " x " + n + " frames"), std::string::npos) << r.second;
  r = run_fc("--period-us 100000");
  EXPECT_EQ(r.first, 2);
  EXPECT_NE(r.second.find("configuration refused"), std::string::npos) << r.second;
  r = run_fc("--tmax-n 2000 --fallback-n 2430");
  EXPECT_EQ(r.first, 2);
  r = run_fc("--tmax-n 3000 --fallback-n 2430 --period-us 200000 --image-size " + n);
  EXPECT_EQ(r.first, 0) << r.second;  // accepted; exits at the end of its input
  std::remove(out.c_str());
}

// ---- the flight computer's own link discipline ----------------------------------------

namespace {
struct ComputerProcess {
  pid_t pid = -1;
  int to_fc = -1;    // its stdin
  int from_fc = -1;  // its stdout
};
ComputerProcess start_computer(int deadline_ms) {
  int in[2], out[2];
  EXPECT_EQ(::pipe(in), 0);
  EXPECT_EQ(::pipe(out), 0);
  ComputerProcess p;
  p.pid = ::fork();
  if (p.pid == 0) {
    ::dup2(in[0], 0);
    ::dup2(out[1], 1);
    ::close(in[1]);
    ::close(out[0]);
    const std::string d = std::to_string(deadline_ms);
    ::execl(PINPOINT_FLIGHT_COMPUTER, PINPOINT_FLIGHT_COMPUTER, "--deadline-ms", d.c_str(),
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::close(in[0]);
  ::close(out[1]);
  p.to_fc = in[1];
  p.from_fc = out[0];
  ::fcntl(p.from_fc, F_SETFL, ::fcntl(p.from_fc, F_GETFL) | O_NONBLOCK);
  ::fcntl(p.from_fc, F_SETPIPE_SZ, 4096);  // a small pipe: a reader that never drains fills it in about a second
  return p;
}
int wait_status(pid_t pid) {
  int status = 0;
  for (int i = 0; i < 300; ++i) {  // 3 s at most
    if (::waitpid(pid, &status, WNOHANG) == pid) return status;
    ::usleep(10000);
  }
  ::kill(pid, SIGKILL);
  ::waitpid(pid, &status, 0);
  return -1;
}
}  // namespace

// A link that drips noise (bytes, never a valid sensor frame) must not keep the computer
// from its timeout's safe command: the deadline runs from the last accepted frame.
TEST(FlightComputer, NoiseOnTheLinkDoesNotDefeatTheDeadline) {
  ::signal(SIGPIPE, SIG_IGN);
  ComputerProcess fc = start_computer(100);
  lk::Decoder d;
  lk::decoder_reset(d);
  int timeouts = 0;
  const auto t0 = std::chrono::steady_clock::now();
  uint8_t noise = 0x37;
  while (std::chrono::steady_clock::now() - t0 < std::chrono::milliseconds(1200)) {
    noise = static_cast<uint8_t>(noise * 73 + 11);
    ASSERT_EQ(::write(fc.to_fc, &noise, 1), 1);
    uint8_t buf[512];
    const ssize_t n = ::read(fc.from_fc, buf, sizeof buf);
    for (ssize_t i = 0; i < n; ++i) {
      if (lk::decoder_push(d, buf[i]) == lk::DecodeResult::kFrame && d.header.type == lk::MsgType::kCommand) {
        lk::CommandMsg m{};
        ASSERT_TRUE(lk::decode_command(d.payload, d.header.length, &m));
        timeouts += (m.link_status & lk::kLinkTimeout) ? 1 : 0;
      }
    }
    ::usleep(20000);
  }
  ::close(fc.to_fc);
  const int status = wait_status(fc.pid);
  ::close(fc.from_fc);
  // 1.2 s at a 100 ms deadline: 12 are due; the scheduler may cost a few.
  EXPECT_GE(timeouts, 8) << "safe commands on timeout while noise arrived";
  EXPECT_TRUE(WIFEXITED(status)) << "status " << status;
}

// A reader that goes away: the computer ends by itself (exit status 0), not by SIGPIPE.
TEST(FlightComputer, AReaderThatGoesAwayEndsItCleanly) {
  ComputerProcess fc = start_computer(50);
  ::close(fc.from_fc);  // nobody reads its commands: its first timeout command meets EPIPE
  const int status = wait_status(fc.pid);
  ::close(fc.to_fc);
  ASSERT_NE(status, -1) << "still running after 3 s";
  EXPECT_FALSE(WIFSIGNALED(status)) << "killed by signal " << WTERMSIG(status);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
}

// A reader that never drains: the write is bounded by the deadline, then it stops.
TEST(FlightComputer, AReaderThatNeverDrainsDoesNotBlockItForever) {
  ComputerProcess fc = start_computer(20);  // a timeout command every 20 ms fills the 4 KiB pipe in ~1 s
  const auto t0 = std::chrono::steady_clock::now();
  int status = 0;
  pid_t done = 0;
  while (done == 0 && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(15)) {
    done = ::waitpid(fc.pid, &status, WNOHANG);
    ::usleep(50000);
  }
  if (done == 0) {
    ::kill(fc.pid, SIGKILL);
    ::waitpid(fc.pid, &status, 0);
  }
  ::close(fc.to_fc);
  ::close(fc.from_fc);
  EXPECT_EQ(done, fc.pid) << "still blocked after 15 s";
  EXPECT_TRUE(WIFEXITED(status)) << status;
}
