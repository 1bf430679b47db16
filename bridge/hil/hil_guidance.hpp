// The learned policy flown on a separate flight-computer process through the rig link,
// behind the simulator's Guidance interface, with fault injection from the simulator's
// side and link measurements (latency, deadline misses, lost/rejected/repeated frames).
#pragma once
#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "bridge/hil/flight_link.hpp"
#include "sim/guidance.hpp"

namespace pinpoint {

enum class LinkFault {
  kNone,
  kCrc,             // one payload byte flipped: the CRC fails
  kDrop,            // the sensor frame is not sent
  kDuplicate,       // the sensor frame is sent twice
  kOutOfOrder,      // after the frame, the previous one is sent again
  kDelay,           // the frame is sent `param` ms late
  kTruncate,        // only the first half of the frame is sent
  kNanPayload,      // altitude and vertical velocity NaN (valid CRC)
  kGarbagePayload,  // pixels and altimeter random bits (valid CRC)
  kStall,           // nothing is sent for `param` consecutive steps
  kKill,            // the flight-computer process is killed
};
LinkFault parse_link_fault(const std::string& name);  // InputError when unknown
std::string link_fault_name(LinkFault f);
std::vector<LinkFault> all_link_faults();

struct FaultPlan {
  LinkFault kind = LinkFault::kNone;
  int start_step = 20;  // first step (of every episode) with the fault
  int every = 50;       // then every `every` steps (0: once)
  int param = 0;        // delay [ms] or stall length [steps]; 0: the kind's default
};

struct LinkEpisodeStats {
  int64_t id = 0;
  int64_t steps = 0;
  int64_t injected = 0;
  int64_t replies = 0;
  int64_t lost = 0;             // steps without a reply by the deadline
  int64_t deadline_misses = 0;  // replies later than the deadline, or none
  int64_t repeated = 0;         // replies to a frame already answered, unsolicited ones
  int64_t rejected = 0;         // replies whose link status reports a discarded frame
  uint32_t status_bits = 0;     // OR of the executive's status words received
  uint32_t link_bits = 0;       // OR of the link status words received
  bool fc_killed = false;       // by the harness (the kill fault)
  bool fc_crashed = false;      // gone without being killed: a defect of the flight computer
  bool fc_stuck = false;        // stopped reading (a send ran past the deadline): killed by the rig
  int fc_restarts = 0;
  std::vector<double> latency_us;
};

// Shared by the guidance instances of one run (one per worker thread).
class LinkStatsSink {
 public:
  void add(LinkEpisodeStats s);
  std::vector<LinkEpisodeStats> sorted() const;

 private:
  mutable std::mutex mutex_;
  std::vector<LinkEpisodeStats> episodes_;
};

struct HilOptions {
  FlightProcessSpec process;
  std::chrono::milliseconds deadline{200};  // per guidance step (the period)
  std::chrono::milliseconds reset_timeout{10000};
  FaultPlan fault;
  bool monitored = false;  // the computer runs the executive's monitor (--assurance 1)
};

class HilGuidance final : public Guidance, public AssuredGuidance {
 public:
  HilGuidance(const HilOptions& options, std::shared_ptr<LinkStatsSink> sink);
  ~HilGuidance() override;
  void reset(const Scenario& scenario) override;
  Vec3 command_n(const Observation& obs) override;
  // The monitor's switch as the commands told it (kStatusAssured, the reasons word).
  AssuranceSwitch assurance_switch() const override { return switch_; }

 private:
  bool fault_now() const;
  // The steps of command_n: the sensor message as the planned fault corrupts it, the frame
  // sent as the fault has it sent (true when it went out), the command answering `seq`
  // awaited until the deadline (true when it came).
  void corrupt_payload(bool inject, flight::link::SensorMsg& msg);
  bool send_sensor(uint8_t* frame, size_t n, bool inject, std::chrono::steady_clock::time_point deadline);
  bool await_answer(uint32_t seq, std::chrono::steady_clock::time_point t0,
                    std::chrono::steady_clock::time_point deadline);
  void flush_episode();

  HilOptions options_;
  std::shared_ptr<LinkStatsSink> sink_;
  FlightLink link_;
  uint32_t tx_seq_ = 0;
  int step_ = 0;
  int stall_left_ = 0;
  uint64_t garbage_state_ = 0x9E3779B97F4A7C15ULL;
  Vec3 last_command_ = Vec3::Zero();
  std::vector<uint8_t> previous_frame_;
  bool episode_open_ = false;
  LinkEpisodeStats stats_;
  AssuranceSwitch switch_;
};

}  // namespace pinpoint
