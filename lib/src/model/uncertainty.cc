#include "adrcert/model/uncertainty.h"

#include <string>

#include "adrcert/model/valid_ranges.h"
#include "common/check.h"

namespace adrcert {

namespace {
using internal::Fail;
using internal::Num;

std::string Pair(double lo, double hi) { return internal::PairText(lo, hi); }
std::string At(const std::string& field, Eigen::Index size, Eigen::Index i) {
  return size == 1 ? field : field + "[" + std::to_string(i) + "]";
}
}  // namespace

void ValidateUncertainty(const Uncertainty& u, const Plant& plant) {
  const int n = plant.n();
  if (u.B_scale_lo.size() != u.B_scale_hi.size())
    Fail("uncertainty.B_scale", "ends of different lengths", "one [lo, hi] pair or one per axis");
  if (u.has_B_scale()) {
    const Eigen::Index m = u.B_scale_lo.size();
    if (m != 1 && m != n)
      Fail("uncertainty.B_scale", std::to_string(m) + " pairs",
           "one [lo, hi] pair or one per axis (" + std::to_string(n) + ")");
    for (Eigen::Index i = 0; i < m; ++i) {
      const std::string f = At("uncertainty.B_scale", m, i);
      const double lo = u.B_scale_lo[i], hi = u.B_scale_hi[i];
      if (!ranges::kBScale.Accepts(lo) || !ranges::kBScale.Accepts(hi))
        Fail(f, Pair(lo, hi), "[lo, hi] with both ends " + ranges::kBScale.Range());
      if (!(lo <= hi)) Fail(f, Pair(lo, hi), "[lo, hi] with lo <= hi");
    }
    // Every corner's B = diag(s)·B0 within the plant's limits (conditioning of B⁻¹).
    const Eigen::Index corners = Eigen::Index{1} << m;
    for (Eigen::Index c = 0; c < corners; ++c) {
      Eigen::VectorXd s(n);
      for (int i = 0; i < n; ++i) {
        const Eigen::Index k = m == 1 ? 0 : i;
        s[i] = (c >> k) & 1 ? u.B_scale_hi[k] : u.B_scale_lo[k];
      }
      const Eigen::MatrixXd B = s.asDiagonal() * plant.B_model;
      if (ConditionNumber(B) > kMaxInputMatrixCondition)
        Fail("uncertainty.B_scale",
             "a corner with cond(diag(s)*B_model) = " + Num(ConditionNumber(B)),
             "corners whose gain keeps cond <= " + Num(kMaxInputMatrixCondition));
    }
  }
  if (u.T_lo.size() != u.T_hi.size())
    Fail("uncertainty.T", "ends of different lengths", "one [lo, hi] pair or one per axis");
  if (u.has_T()) {
    if (u.T_lo.size() != n)
      Fail("uncertainty.T", std::to_string(u.T_lo.size()) + " pairs",
           "one [lo, hi] pair or one per axis (" + std::to_string(n) + ")");
    for (int i = 0; i < n; ++i) {
      const std::string f = At("uncertainty.T", n, i);
      const double lo = u.T_lo[i], hi = u.T_hi[i];
      if (!ranges::kTimeConstant.Accepts(hi) || !(lo == 0.0 || ranges::kTimeConstant.Accepts(lo)))
        Fail(f, Pair(lo, hi),
             "[lo, hi] with hi " + ranges::kTimeConstant.Range() + " and lo 0 or in that range");
      if (!(lo <= hi)) Fail(f, Pair(lo, hi), "[lo, hi] with lo <= hi");
    }
  }
}

}  // namespace adrcert
