// bridge/flight_config.hpp - the flight executive's configuration derived from the world's,
// the one place where the two meet. eval, hil (passed to the flight computer at its
// start), train and export all take it from here, so the executive limits thrust to the
// vehicle's Tmax, expects the world's guidance period and falls back to hover thrust.
#pragma once

#include <string>
#include <vector>

#include "pinpoint/flight/executive.hpp"
#include "sim/config.hpp"

namespace pinpoint {

// tmax_n = vehicle.tmax_n; period_us = episode.dt_s in us; fallback_thrust_up_n = the
// nominal hover thrust wet_mass * gravity (at most Tmax); the monitor's vehicle model
// (monitor.wet_mass_kg, exhaust velocity, gravity, target height and vz) the world's
// nominal values, the monitor off; the other fields are the flight module's defaults. InputError, naming the world's value and the flight module's, for
// what the flight module cannot honour: a camera.size other than its compiled frame size,
// a guidance period other than the one it was built for, a configuration its init()
// refuses. `source` names the configuration in messages.
flight::FlightConfig flight_config(const Config& world, const std::string& source = "configuration");

// The nominal vehicle the network's acceleration residual compares against
// (flight/context.hpp), as flight_config gives it to the executive: the monitor's vehicle
// model and Tmax. Without flight_config's checks (the trainer's state mode uses it too).
flight::AccelModel accel_model(const Config& world);

// The flight computer's start-up options carrying `c` (flight/fc/flight_computer.cpp
// checks them as init() does and refuses an image size other than its compiled one).
std::vector<std::string> flight_computer_args(const flight::FlightConfig& c, int image_size);

}  // namespace pinpoint
