// tests/nn_gradcheck.hpp - central finite differences (5-point stencil) in double for
// the ground/nn and ground/ppo gradient checks, and seeded random fills.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "ground/nn/tensor.hpp"
#include "common/rng.hpp"

namespace pinpoint::nn::test {

template <class Derived>
void fill_normal(Eigen::MatrixBase<Derived>& m, Rng& rng, double scale) {
  for (Eigen::Index j = 0; j < m.cols(); ++j) {
    for (Eigen::Index i = 0; i < m.rows(); ++i) {
      m(i, j) = static_cast<typename Derived::Scalar>(scale * rng.normal());
    }
  }
}

inline void fill_params(const ParamList<double>& ps, Rng& rng, double scale) {
  for (const auto& p : ps) {
    for (Eigen::Index i = 0; i < p.size; ++i) {
      p.value[i] = scale * rng.normal();
    }
  }
}

struct CheckResult {
  double max_rel = 0.0;  // max |a - n| / max(|a|, |n|) over entries above kZeroGrad
  double max_abs = 0.0;  // max |a - n| over all entries
  long checked = 0;
  long zeros = 0;  // entries with |a| and |n| below kZeroGrad (judged by max_abs)
  long worst = -1;
};

// Below this both gradients count as zero (e.g. a state reset at the window start): the
// finite difference is then pure roundoff (~eps |L| / h), no relative error exists.
inline constexpr double kZeroGrad = 1e-9;

// d loss / d v[i] by the 5-point stencil (error O(h^4), roundoff ~ eps |L| / h).
template <class F>
double numeric_derivative(double* v, F&& loss, double h) {
  const double v0 = *v;
  *v = v0 + 2 * h;
  const double lp2 = loss();
  *v = v0 + h;
  const double lp1 = loss();
  *v = v0 - h;
  const double lm1 = loss();
  *v = v0 - 2 * h;
  const double lm2 = loss();
  *v = v0;
  return (-lp2 + 8 * lp1 - 8 * lm1 + lm2) / (12 * h);
}

inline void accumulate(CheckResult& r, double a, double n, long index) {
  const double abs_err = std::fabs(a - n);
  r.max_abs = std::max(r.max_abs, abs_err);
  ++r.checked;
  const double scale = std::max(std::fabs(a), std::fabs(n));
  if (scale < kZeroGrad) {
    ++r.zeros;
    return;
  }
  const double rel = abs_err / scale;
  if (rel > r.max_rel) {
    r.max_rel = rel;
    r.worst = index;
  }
}

// Checks `count` entries of value[0..size) (all if count >= size; else evenly strided)
// against the analytic gradient `grad`.
template <class F>
CheckResult check_tensor(double* value, const double* grad, Eigen::Index size, F&& loss, Eigen::Index count = 1 << 30,
                         double h = 1e-4) {
  CheckResult r;
  const Eigen::Index step = count >= size ? 1 : std::max<Eigen::Index>(1, size / count);
  for (Eigen::Index i = 0; i < size; i += step) {
    const double n = numeric_derivative(value + i, loss, h);
    accumulate(r, grad[i], n, static_cast<long>(i));
  }
  return r;
}

inline void report(const std::string& what, const CheckResult& r) {
  std::printf("[gradcheck] %-26s checked %6ld (zero %3ld)  max rel %.3e  max abs %.3e\n", what.c_str(), r.checked,
              r.zeros, r.max_rel, r.max_abs);
}

}  // namespace pinpoint::nn::test
