#include "bridge/hil/hil_guidance.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <thread>

#include "bridge/flight_inputs.hpp"
#include "bridge/flight_policy.hpp"
#include "common/error.hpp"

namespace pinpoint {

namespace lk = flight::link;
using Clock = std::chrono::steady_clock;

namespace {
const std::pair<LinkFault, const char*> kFaultNames[] = {{LinkFault::kNone, "none"},
                                                         {LinkFault::kCrc, "crc"},
                                                         {LinkFault::kDrop, "drop"},
                                                         {LinkFault::kDuplicate, "duplicate"},
                                                         {LinkFault::kOutOfOrder, "out_of_order"},
                                                         {LinkFault::kDelay, "delay"},
                                                         {LinkFault::kTruncate, "truncate"},
                                                         {LinkFault::kNanPayload, "nan_payload"},
                                                         {LinkFault::kGarbagePayload, "garbage_payload"},
                                                         {LinkFault::kStall, "stall"},
                                                         {LinkFault::kKill, "kill"}};
}  // namespace

LinkFault parse_link_fault(const std::string& name) {
  for (const auto& [f, n] : kFaultNames) {
    if (name == n) return f;
  }
  std::string known;
  for (const auto& [f, n] : kFaultNames) known += (known.empty() ? "" : ", ") + std::string(n);
  throw InputError("--inject: unknown fault '" + name + "' (known: " + known + ")");
}

std::string link_fault_name(LinkFault f) {
  for (const auto& [k, n] : kFaultNames) {
    if (k == f) return n;
  }
  return "?";
}

std::vector<LinkFault> all_link_faults() {
  std::vector<LinkFault> v;
  for (const auto& [f, n] : kFaultNames) {
    if (f != LinkFault::kNone) v.push_back(f);
  }
  return v;
}

void LinkStatsSink::add(LinkEpisodeStats s) {
  std::lock_guard<std::mutex> lock(mutex_);
  episodes_.push_back(std::move(s));
}

std::vector<LinkEpisodeStats> LinkStatsSink::sorted() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<LinkEpisodeStats> v = episodes_;
  std::sort(v.begin(), v.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
  return v;
}

HilGuidance::HilGuidance(const HilOptions& options, std::shared_ptr<LinkStatsSink> sink)
    : options_(options), sink_(std::move(sink)), link_(options.process) {
  link_.start();
}

HilGuidance::~HilGuidance() {
  flush_episode();
  link_.stop(std::chrono::milliseconds(1000));
}

void HilGuidance::flush_episode() {
  if (!episode_open_) return;
  stats_.fc_restarts = link_.restarts();
  sink_->add(std::move(stats_));
  stats_ = LinkEpisodeStats{};
  episode_open_ = false;
}

void HilGuidance::reset(const Scenario& scenario) {
  flush_episode();
  episode_open_ = true;
  stats_.id = scenario.id;
  step_ = 0;
  stall_left_ = 0;
  last_command_.setZero();
  switch_ = AssuranceSwitch{};
  switch_.monitored = options_.monitored;
  previous_frame_.clear();
  if (!link_.alive()) link_.start();  // a computer killed in an earlier episode comes back
  const uint32_t seq = tx_seq_++;
  const lk::Header h{lk::MsgType::kReset, 0, 0, seq, 0};
  bool acked = false;
  const auto deadline = Clock::now() + options_.reset_timeout;
  if (link_.send_frame(h, nullptr, deadline)) {
    for (int guard = 0; guard < 1000 && !acked; ++guard) {
      const auto c = link_.receive_command(deadline);
      if (!c) break;
      acked = c->ack_seq == seq;
    }
  }
  if (!acked) {
    // A computer that cannot even acknowledge a reset (not a flight computer, not
    // executable, crashing at start, silent) would fly the whole run on held commands.
    std::string program;
    for (const auto& w : options_.process.argv) program += (program.empty() ? "" : " ") + w;
    // A computer that closed the link is exiting: give it a moment to be reaped.
    for (int i = 0; i < 40 && link_.alive(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    const std::string state = link_.exit_description();
    link_.kill_process();
    throw InputError("--flight-exe: the flight computer did not acknowledge the reset of episode " +
                     std::to_string(scenario.id) + " within " + std::to_string(options_.reset_timeout.count()) +
                     " ms (" + state + "): `" + program + "` is not a working pinpoint flight computer");
  }
}

bool HilGuidance::fault_now() const {
  const FaultPlan& f = options_.fault;
  if (f.kind == LinkFault::kNone || step_ < f.start_step) return false;
  if (f.every <= 0) return step_ == f.start_step;
  return (step_ - f.start_step) % f.every == 0;
}

void HilGuidance::corrupt_payload(bool inject, lk::SensorMsg& msg) {
  const FaultPlan& plan = options_.fault;
  if (inject && plan.kind == LinkFault::kNanPayload) {
    msg.altitude_m = std::numeric_limits<float>::quiet_NaN();
    msg.vertical_velocity_mps = std::numeric_limits<float>::quiet_NaN();
  }
  if (inject && plan.kind == LinkFault::kGarbagePayload) {
    auto next = [this]() {
      garbage_state_ ^= garbage_state_ << 13;
      garbage_state_ ^= garbage_state_ >> 7;
      garbage_state_ ^= garbage_state_ << 17;
      return static_cast<uint32_t>(garbage_state_);
    };
    for (float& p : msg.pixels) {
      const uint32_t bits = next();
      std::memcpy(&p, &bits, 4);
    }
    const uint32_t a = next(), v = next();
    std::memcpy(&msg.altitude_m, &a, 4);
    std::memcpy(&msg.vertical_velocity_mps, &v, 4);
  }
}

bool HilGuidance::send_sensor(uint8_t* frame, size_t n, bool inject, Clock::time_point deadline) {
  const FaultPlan& plan = options_.fault;
  if (inject && plan.kind == LinkFault::kStall) stall_left_ = plan.param > 0 ? plan.param : 5;
  if (inject && plan.kind == LinkFault::kKill) {
    link_.kill_process();
    stats_.fc_killed = true;
  }
  bool sent = false;
  if (!link_.alive()) {
    if (!stats_.fc_killed && !stats_.fc_stuck) stats_.fc_crashed = true;
  } else if (stall_left_ > 0) {
    --stall_left_;
    std::this_thread::sleep_until(deadline);  // the link is silent for this period
  } else if (inject && plan.kind == LinkFault::kDrop) {
    std::this_thread::sleep_until(deadline);
  } else if (inject && plan.kind == LinkFault::kCrc) {
    frame[lk::kHeaderBytes + 13] ^= 0x5A;
    sent = link_.send_bytes(frame, n, deadline);
  } else if (inject && plan.kind == LinkFault::kTruncate) {
    sent = link_.send_bytes(frame, n / 2, deadline);
  } else {
    if (inject && plan.kind == LinkFault::kDelay) {
      std::this_thread::sleep_for(std::chrono::milliseconds(plan.param > 0 ? plan.param : 50));
    }
    sent = link_.send_bytes(frame, n, deadline);
    if (sent && inject && plan.kind == LinkFault::kDuplicate) sent = link_.send_bytes(frame, n, deadline);
    if (sent && inject && plan.kind == LinkFault::kOutOfOrder && !previous_frame_.empty()) {
      sent = link_.send_bytes(previous_frame_.data(), previous_frame_.size(), deadline);
    }
  }
  if (!sent && link_.write_timed_out()) {
    // The computer stopped reading and the link is full: the step misses its deadline,
    // and the computer is killed as the kill fault does (restarted at the next episode).
    link_.kill_process();
    stats_.fc_stuck = true;
  }
  previous_frame_.assign(frame, frame + n);
  return sent;
}

bool HilGuidance::await_answer(uint32_t seq, Clock::time_point t0, Clock::time_point deadline) {
  for (int guard = 0; guard < 64; ++guard) {
    const auto c = link_.receive_command(deadline);
    if (!c) break;
    stats_.status_bits |= c->status;
    stats_.link_bits |= c->link_status;
    if (c->link_status & (lk::kLinkCrcError | lk::kLinkBadLength | lk::kLinkBadPayload | lk::kLinkSeqOutOfOrder)) {
      ++stats_.rejected;
    }
    if (c->ack_seq != seq) {
      ++stats_.repeated;  // an answer to an earlier frame, a duplicate, or unsolicited
      continue;
    }
    ++stats_.replies;
    stats_.latency_us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
    last_command_ = world_command(c->thrust_n);
    if ((c->status & flight::kStatusAssured) != 0u && switch_.step < 0) {
      switch_.step = c->steps;  // the executive's step count: its switch_step
      switch_.reason = monitor_reason_names(c->assurance);
    }
    return true;
  }
  return false;
}

Vec3 HilGuidance::command_n(const Observation& obs) {
  const bool inject = fault_now();
  ++stats_.steps;
  ++step_;
  if (inject) ++stats_.injected;

  lk::SensorMsg msg{};
  int64_t t_us = 0;
  observation_to_sensor(obs, msg, &t_us);
  corrupt_payload(inject, msg);
  uint8_t payload[lk::kSensorPayloadBytes];
  lk::encode_sensor(msg, payload);
  const uint32_t seq = tx_seq_++;
  const lk::Header h{lk::MsgType::kSensor, 0, static_cast<uint16_t>(lk::kSensorPayloadBytes), seq, t_us};
  uint8_t frame[lk::kMaxFrameBytes];
  const size_t n = lk::encode_frame(h, payload, frame, sizeof frame);

  const auto t0 = Clock::now();
  const auto deadline = t0 + options_.deadline;
  const bool sent = send_sensor(frame, n, inject, deadline);
  const bool answered = sent && await_answer(seq, t0, deadline);
  if (!answered) {
    ++stats_.lost;
    ++stats_.deadline_misses;
    // Dead, or its link closed: the rest of the episode flies on failed or unanswered
    // frames at once, and may end before its process is reaped.
    if ((!link_.alive() || link_.closed()) && !stats_.fc_killed && !stats_.fc_stuck) stats_.fc_crashed = true;
  }
  // Without an answer the actuators hold the last command they were given.
  return last_command_;
}

}  // namespace pinpoint
