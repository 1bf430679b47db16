// The navigation error against altitude: TRN fixes and filter estimates of many steps
// binned by the true height above the ground of the footprint, as a table (CSV) and a
// figure (PNG, drawn with OpenCV).
#pragma once
#include <string>
#include <vector>

#include "nav/trn_guidance.hpp"

namespace pinpoint::nav {

struct NavBand {
  double alt_lo_m = 0.0, alt_hi_m = 0.0;
  long steps = 0;
  long fixes = 0;            // valid fixes
  long accepted = 0;         // fixes the filter's gate accepted
  double fix_rms_m = 0.0;    // horizontal error of the valid fixes
  double fix_sigma_m = 0.0;  // RMS of their predicted 1-sigma (sqrt of half the trace)
  double fix_rms_px = 0.0;   // fix error in frame pixels
  double est_rms_m = 0.0;    // horizontal error of the filter's estimate
  double est_vel_rms_mps = 0.0;
  double nees = 0.0;  // mean normalised estimation error squared (6 dof)
};

class NavProfile {
 public:
  NavProfile(double alt_lo_m, double alt_hi_m, double band_m, int frame_size, double k);
  void add(const NavStep& s);
  std::vector<NavBand> bands() const;
  int frame_size() const { return n_; }

 private:
  struct Acc {
    long steps = 0, fixes = 0, accepted = 0;
    double fix_e2 = 0, fix_s2 = 0, fix_px2 = 0, est_e2 = 0, vel_e2 = 0, nees = 0;
  };
  double lo_, hi_, band_;
  int n_;
  double k_;
  std::vector<Acc> acc_;
};

// CSV: one row per (frame size, band); header included.
std::string nav_profile_csv(const std::vector<NavProfile>& profiles);
// Markdown table of the same rows.
std::string nav_profile_table(const std::vector<NavProfile>& profiles);
// Fix and estimate RMS against altitude, one colour per frame size, log scale.
void write_nav_profile_png(const std::string& path, const std::vector<NavProfile>& profiles);

}  // namespace pinpoint::nav
