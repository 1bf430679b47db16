// The injected faults of bridge/flight_fault.hpp: the spec's parse and its refusals, the
// drawn bit (reproducible, inside the blob, spread over it), and what each fault does to
// the weights; and the in-process policy flying them with the monitor on and off.
#include <gtest/gtest.h>

#include <cstring>
#include <memory>
#include <set>

#include "bridge/flight_fault.hpp"
#include "common/error.hpp"
#include "generated/random_seed1.hpp"

namespace {

using pinpoint::FlightFault;
using pinpoint::FlightFaultKind;
namespace fl = pinpoint::flight;

TEST(FlightFault, ParsesEachKindAndNamesItBack) {
  EXPECT_EQ(pinpoint::parse_flight_fault("none").kind, FlightFaultKind::kNone);
  const FlightFault w = pinpoint::parse_flight_fault("weight-flip@20");
  EXPECT_EQ(w.kind, FlightFaultKind::kWeightFlip);
  EXPECT_EQ(w.t_s, 20.0);
  const FlightFault s = pinpoint::parse_flight_fault("stuck-thrust@12.5");
  EXPECT_EQ(s.kind, FlightFaultKind::kStuckThrust);
  EXPECT_EQ(s.t_s, 12.5);
  const FlightFault f = pinpoint::parse_flight_fault("frozen-frame@20+5");
  EXPECT_EQ(f.kind, FlightFaultKind::kFrozenFrame);
  EXPECT_EQ(f.duration_s, 5.0);
  EXPECT_EQ(pinpoint::flight_fault_name(f), "frozen-frame@20+5");
  EXPECT_EQ(pinpoint::flight_fault_name(w), "weight-flip@20");
}

TEST(FlightFault, RefusesWhatItCannotRead) {
  for (const char* bad : {"", "weight-flip", "weight-flip@", "weight-flip@-1", "weight-flip@x", "frozen-frame@20",
                          "frozen-frame@20+", "frozen-frame@20+nan", "bit-rot@3", "stuck-thrust@1e999"}) {
    try {
      (void)pinpoint::parse_flight_fault(bad, "--fault");
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const pinpoint::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("--fault"), std::string::npos) << e.what();
    }
  }
}

TEST(FlightFault, TheBitIsReproducibleInsideTheBlobAndSpread) {
  const FlightFault f = pinpoint::parse_flight_fault("weight-flip@20");
  const std::uint64_t n = sizeof(fl::WeightBlobF32);
  std::set<std::uint64_t> bits;
  for (int id = 0; id < 200; ++id) {
    const std::uint64_t b = pinpoint::fault_bit(f, id, n);
    EXPECT_EQ(b, pinpoint::fault_bit(f, id, n));
    EXPECT_LT(b, 8 * n);
    bits.insert(b);
  }
  EXPECT_GT(bits.size(), 195u);
  EXPECT_GT(*bits.rbegin(), 4 * n);  // reaches the blob's second half
}

TEST(FlightFault, FlipChangesOneBitAndStuckThrustOnlyTheZOutput) {
  auto w = std::make_unique<fl::WeightBlobF32>(fl::generated::random_seed1::kWeightsF32);
  const auto& ref = fl::generated::random_seed1::kWeightsF32;
  pinpoint::flip_bit(reinterpret_cast<std::uint8_t*>(w.get()), sizeof *w, 8 * 1000 + 3);
  const auto* a = reinterpret_cast<const std::uint8_t*>(w.get());
  const auto* b = reinterpret_cast<const std::uint8_t*>(&ref);
  int differing = 0;
  for (size_t i = 0; i < sizeof *w; ++i) differing += a[i] != b[i] ? 1 : 0;
  EXPECT_EQ(differing, 1);
  EXPECT_EQ(a[1000] ^ b[1000], 1 << 3);
  auto s = std::make_unique<fl::WeightBlobF32>(ref);
  pinpoint::stick_thrust(*s);
  EXPECT_EQ(s->fc3.bias[2], 1.0e3f);
  EXPECT_EQ(s->fc3.bias[0], ref.fc3.bias[0]);
}

}  // namespace
