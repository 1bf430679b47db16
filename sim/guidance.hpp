// A guidance law as the simulator flies it: one observation in, one thrust command [N,
// target frame] out, at the guidance rate. The learned policy (through the flight
// module) and the ZEM/ZEV baseline both fit behind this interface; tools/ wires them.
#pragma once
#include <functional>
#include <memory>
#include <string>

#include "sim/observation.hpp"
#include "sim/scenario.hpp"
#include "sim/vec.hpp"

namespace pinpoint {

// A guidance law that flies a navigation estimate reports its error against the true
// state at its latest step (for an episode: the last step before touchdown).
struct NavigationError {
  bool valid = false;
  double pos_m = 0.0;
  double vel_mps = 0.0;
};

class Guidance {
 public:
  virtual ~Guidance() = default;
  // Start of an episode: clear any memory (e.g. a recurrent state).
  virtual void reset(const Scenario& scenario) = 0;
  virtual Vec3 command_n(const Observation& obs) = 0;
};

// What a guidance that flies its own navigation estimate adds (nav/: the TRN laws): the
// records of a batch carry its error at touchdown. Laws on the true state do not have it.
class NavigatingGuidance {
 public:
  virtual ~NavigatingGuidance() = default;
  virtual NavigationError navigation_error() const = 0;
};

// What a guidance that reports a state estimate as telemetry adds (the flight network's
// read-out, which never commands): the records of a batch carry the estimate's error at
// the last step it was reported.
class EstimatingGuidance {
 public:
  virtual ~EstimatingGuidance() = default;
  virtual NavigationError estimate_error() const = 0;
};

// Each worker thread makes its own guidance instance.
using GuidanceFactory = std::function<std::unique_ptr<Guidance>()>;

// What a guidance with a runtime monitor adds (the flight module's assurance): whether and
// when its fallback took over, and why; the records of a batch carry it.
struct AssuranceSwitch {
  bool monitored = false;  // a monitor watched this episode
  int64_t step = -1;       // the guidance step (from 1) at which the fallback took over; -1: never
  std::string reason;      // the monitor's reasons at the switch, joined with '+' ("" if none)
};
class AssuredGuidance {
 public:
  virtual ~AssuredGuidance() = default;
  virtual AssuranceSwitch assurance_switch() const = 0;
};

}  // namespace pinpoint
