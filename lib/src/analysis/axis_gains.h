#pragma once
// The scaled gains of one axis, and whether two axes have the same ones (the one-axis
// reductions of certified_edge.cc and robust_certified_edge.cc).

#include <Eigen/Core>

#include "adrcert/model/gains.h"

namespace adrcert::internal {

/// Axis i of g alone (n = 1; ω and κ kept).
inline ScaledGains OneAxisGains(const ScaledGains& g, int i) {
  ScaledGains a = g;
  for (Eigen::VectorXd* k : {&a.k1, &a.k2, &a.k3, &a.kp, &a.kd})
    *k = Eigen::VectorXd::Constant(1, (*k)[i]);
  return a;
}

/// Axes i and j have the same K̄ (exactly).
inline bool SameAxisGains(const ScaledGains& g, int i, int j) {
  return g.k1[i] == g.k1[j] && g.k2[i] == g.k2[j] && g.k3[i] == g.k3[j] && g.kp[i] == g.kp[j] &&
         g.kd[i] == g.kd[j];
}

}  // namespace adrcert::internal
