#include "nav/nav_profile.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <Eigen/Cholesky>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common/error.hpp"
#include "common/format.hpp"
#include "common/output_files.hpp"

namespace pinpoint::nav {

NavProfile::NavProfile(double lo, double hi, double band, int frame_size, double k)
    : lo_(lo), hi_(hi), band_(band), n_(frame_size), k_(k), acc_(static_cast<size_t>(std::ceil((hi - lo) / band))) {}

void NavProfile::add(const NavStep& s) {
  if (!(s.true_alt_m >= lo_ && s.true_alt_m < hi_)) return;
  Acc& a = acc_[static_cast<size_t>((s.true_alt_m - lo_) / band_)];
  ++a.steps;
  if (s.fix.valid) {
    ++a.fixes;
    a.accepted += s.fix_accepted ? 1 : 0;
    const double e2 = (s.fix.xy_m - s.r_true_m.head<2>()).squaredNorm();
    a.fix_e2 += e2;
    a.fix_s2 += 0.5 * s.fix.cov_m2.trace();
    const double px = k_ * s.true_alt_m / n_;
    a.fix_px2 += e2 / (px * px);
  }
  a.est_e2 += (s.r_est_m - s.r_true_m).head<2>().squaredNorm();
  a.vel_e2 += (s.v_est_mps - s.v_true_mps).squaredNorm();
  Vec6 e;
  e << s.r_est_m - s.r_true_m, s.v_est_mps - s.v_true_mps;
  a.nees += e.dot(s.P.ldlt().solve(e));
}

std::vector<NavBand> NavProfile::bands() const {
  std::vector<NavBand> out;
  for (size_t i = 0; i < acc_.size(); ++i) {
    const Acc& a = acc_[i];
    NavBand b;
    b.alt_lo_m = lo_ + band_ * static_cast<double>(i);
    b.alt_hi_m = b.alt_lo_m + band_;
    b.steps = a.steps;
    b.fixes = a.fixes;
    b.accepted = a.accepted;
    const double nf = std::max<double>(1.0, static_cast<double>(a.fixes)),
                 ns = std::max<double>(1.0, static_cast<double>(a.steps));
    b.fix_rms_m = a.fixes ? std::sqrt(a.fix_e2 / nf) : std::nan("");
    b.fix_sigma_m = a.fixes ? std::sqrt(a.fix_s2 / nf) : std::nan("");
    b.fix_rms_px = a.fixes ? std::sqrt(a.fix_px2 / nf) : std::nan("");
    b.est_rms_m = a.steps ? std::sqrt(a.est_e2 / ns) : std::nan("");
    b.est_vel_rms_mps = a.steps ? std::sqrt(a.vel_e2 / ns) : std::nan("");
    b.nees = a.steps ? a.nees / ns : std::nan("");
    out.push_back(b);
  }
  return out;
}

namespace {
std::string f3(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}
}  // namespace

std::string nav_profile_csv(const std::vector<NavProfile>& profiles) {
  std::ostringstream os;
  os << "frame_px,alt_lo_m,alt_hi_m,steps,fixes,accepted,fix_rms_m,fix_sigma_m,fix_rms_px,est_rms_m,est_vel_rms_mps,"
        "nees\n";
  for (const NavProfile& p : profiles) {
    for (const NavBand& b : p.bands()) {
      os << p.frame_size() << ',' << format_double(b.alt_lo_m) << ',' << format_double(b.alt_hi_m) << ',' << b.steps
         << ',' << b.fixes << ',' << b.accepted << ',' << format_double(b.fix_rms_m) << ','
         << format_double(b.fix_sigma_m) << ',' << format_double(b.fix_rms_px) << ',' << format_double(b.est_rms_m)
         << ',' << format_double(b.est_vel_rms_mps) << ',' << format_double(b.nees) << '\n';
    }
  }
  return os.str();
}

std::string nav_profile_table(const std::vector<NavProfile>& profiles) {
  std::ostringstream os;
  os << "| frame | altitude [m] | steps | fixes (accepted) | fix RMS [m] | fix sigma [m] | fix RMS [px] | estimate RMS "
        "[m] | velocity RMS [m/s] | NEES |\n"
     << "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const NavProfile& p : profiles) {
    for (const NavBand& b : p.bands()) {
      if (b.steps == 0) continue;
      os << "| " << p.frame_size() << " px | " << b.alt_lo_m << "-" << b.alt_hi_m << " | " << b.steps << " | "
         << b.fixes << " (" << b.accepted << ") | " << f3(b.fix_rms_m) << " | " << f3(b.fix_sigma_m) << " | "
         << f3(b.fix_rms_px) << " | " << f3(b.est_rms_m) << " | " << f3(b.est_vel_rms_mps) << " | " << f3(b.nees)
         << " |\n";
    }
  }
  return os.str();
}

namespace {
// The figure's frame: height linear across, error logarithmic up, in pixels of a w x h image.
struct ProfileAxes {
  int w = 900, h = 600, ml = 80, mr = 30, mt = 40, mb = 60;
  double alt_lo = 1e300, alt_hi = -1e300, l_lo = 0.0, l_hi = 0.0;
  cv::Point operator()(double alt, double e) const {
    return cv::Point(ml + static_cast<int>((alt - alt_lo) / (alt_hi - alt_lo) * (w - ml - mr)),
                     h - mb - static_cast<int>((std::log10(e) - l_lo) / (l_hi - l_lo) * (h - mt - mb)));
  }
};

ProfileAxes profile_axes(const std::string& path, const std::vector<NavProfile>& profiles) {
  ProfileAxes ax;
  double e_lo = 1e300, e_hi = -1e300;
  for (const NavProfile& p : profiles) {
    for (const NavBand& b : p.bands()) {
      if (b.steps == 0) continue;
      ax.alt_lo = std::min(ax.alt_lo, b.alt_lo_m);
      ax.alt_hi = std::max(ax.alt_hi, b.alt_hi_m);
      for (double e : {b.fix_rms_m, b.est_rms_m}) {
        if (std::isfinite(e) && e > 0) {
          e_lo = std::min(e_lo, e);
          e_hi = std::max(e_hi, e);
        }
      }
    }
  }
  if (!(ax.alt_hi > ax.alt_lo) || !(e_hi > 0)) throw InputError(path + ": no navigation steps to plot");
  ax.l_lo = std::floor(std::log10(e_lo));
  ax.l_hi = std::ceil(std::log10(e_hi)) + (e_hi == e_lo ? 1 : 0);
  return ax;
}

void draw_profile_grid(cv::Mat& img, const ProfileAxes& ax) {
  const cv::Scalar black(0, 0, 0), grey(200, 200, 200);
  for (double l = ax.l_lo; l <= ax.l_hi; l += 1) {
    cv::line(img, ax(ax.alt_lo, std::pow(10, l)), ax(ax.alt_hi, std::pow(10, l)), grey, 1);
    cv::putText(img, f3(std::pow(10, l)) + " m", ax(ax.alt_lo, std::pow(10, l)) + cv::Point(-70, 5),
                cv::FONT_HERSHEY_SIMPLEX, 0.45, black, 1);
  }
  for (double a = std::ceil(ax.alt_lo / 500) * 500; a <= ax.alt_hi; a += 500) {
    cv::line(img, ax(a, std::pow(10, ax.l_lo)), ax(a, std::pow(10, ax.l_hi)), grey, 1);
    cv::putText(img, f3(a), ax(a, std::pow(10, ax.l_lo)) + cv::Point(-15, 20), cv::FONT_HERSHEY_SIMPLEX, 0.45, black,
                1);
  }
  cv::putText(img, "height above ground [m]", cv::Point(ax.w / 2 - 100, ax.h - 15), cv::FONT_HERSHEY_SIMPLEX, 0.55,
              black, 1);
  cv::putText(img, "horizontal error (RMS): solid = TRN fix, dashed = filter estimate", cv::Point(ax.ml, 25),
              cv::FONT_HERSHEY_SIMPLEX, 0.55, black, 1);
}

// One frame size's curves: the fixes solid with dots, the filter's estimate dashed; its
// legend entry is the k-th.
void draw_profile_curves(cv::Mat& img, const ProfileAxes& ax, const NavProfile& p, const cv::Scalar& c, int k) {
  std::vector<cv::Point> fix, est;
  for (const NavBand& b : p.bands()) {
    const double mid = 0.5 * (b.alt_lo_m + b.alt_hi_m);
    if (b.fixes > 0 && b.fix_rms_m > 0) fix.push_back(ax(mid, b.fix_rms_m));
    if (b.steps > 0 && b.est_rms_m > 0) est.push_back(ax(mid, b.est_rms_m));
  }
  for (size_t i = 1; i < fix.size(); ++i) cv::line(img, fix[i - 1], fix[i], c, 2, cv::LINE_AA);
  for (size_t i = 1; i < est.size(); ++i) {
    const cv::Point d = est[i] - est[i - 1];
    for (int s = 0; s < 10; s += 2)
      cv::line(img, est[i - 1] + d * (s / 10.0), est[i - 1] + d * ((s + 1) / 10.0), c, 2, cv::LINE_AA);
  }
  for (const cv::Point& q : fix) cv::circle(img, q, 3, c, -1);
  cv::putText(img, std::to_string(p.frame_size()) + " x " + std::to_string(p.frame_size()),
              cv::Point(ax.w - ax.mr - 110, ax.mt + 20 + 22 * k), cv::FONT_HERSHEY_SIMPLEX, 0.55, c, 2);
}
}  // namespace

void write_nav_profile_png(const std::string& path, const std::vector<NavProfile>& profiles) {
  const ProfileAxes ax = profile_axes(path, profiles);
  cv::Mat img(ax.h, ax.w, CV_8UC3, cv::Scalar(255, 255, 255));
  draw_profile_grid(img, ax);
  const cv::Scalar colours[] = {cv::Scalar(200, 60, 20), cv::Scalar(30, 140, 30), cv::Scalar(20, 20, 200),
                                cv::Scalar(150, 0, 150)};
  int k = 0;
  for (const NavProfile& p : profiles) {
    draw_profile_curves(img, ax, p, colours[k % 4], k);
    ++k;
  }
  std::vector<uchar> png;
  if (!cv::imencode(".png", img, png)) throw InputError(path + ": cannot encode the PNG");
  write_file_atomic(path, std::string(png.begin(), png.end()));
}

}  // namespace pinpoint::nav
