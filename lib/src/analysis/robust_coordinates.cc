#include "robust_coordinates.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace adrcert::internal {

using Eigen::VectorXd;

RobustCoordinates::RobustCoordinates(const RobustBox& box, Mode mode) : box_(box), mode_(mode) {
  const int n = box.n();
  if (box.s_common) {
    if (box.s_lo[0] < box.s_hi[0]) coords_.push_back({Kind::kScale, -1, box.s_lo[0], box.s_hi[0]});
  } else {
    for (int i = 0; i < n; ++i)
      if (box.s_lo[i] < box.s_hi[i]) coords_.push_back({Kind::kScale, i, box.s_lo[i], box.s_hi[i]});
  }
  for (int i = 0; i < n; ++i) {
    const double lo = box.T_lo[i], hi = box.T_hi[i];
    if (mode == Mode::kFrozen) {
      if (lo < hi) {
        Coordinate c{Kind::kLag, i, lo > 0.0 ? lo : kVanishingLagRatio * hi, hi, true, lo == 0.0};
        coords_.push_back(c);
      }
    } else if (lo > 0.0 && lo < hi) {
      coords_.push_back({Kind::kLag, i, 1.0 / hi, 1.0 / lo});  // τ vertices
    }
  }
  for (int i = 0; i < n; ++i)
    if (box.friction_lo[i] < box.friction_hi[i])
      coords_.push_back({Kind::kFriction, i, box.friction_lo[i], box.friction_hi[i]});
  for (int i = 0; i < n; ++i)
    if (box.compensation_lo[i] < box.compensation_hi[i]) {
      coords_.push_back({mode == Mode::kFrozen ? Kind::kSlope : Kind::kSecant, i,
                         box.compensation_lo[i], box.compensation_hi[i]});
      if (mode == Mode::kVertices)
        coords_.push_back({Kind::kSlope, i, box.compensation_lo[i], box.compensation_hi[i]});
    }
}

RobustPoint RobustCoordinates::Base() const {
  RobustPoint p;
  p.s = box_.s_lo;
  p.tau = box_.T_hi.cwiseInverse();
  p.friction = box_.friction_lo;
  p.secant = box_.compensation_lo;
  p.slope = box_.compensation_lo;
  return p;
}

void RobustCoordinates::Apply(const Coordinate& c, double u, RobustPoint& p) const {
  double x = c.log ? c.lo * std::pow(c.hi / c.lo, u) : c.lo + u * (c.hi - c.lo);
  if (u <= 0.0) x = c.lo;
  if (u >= 1.0) x = c.hi;
  switch (c.kind) {
    case Kind::kScale:
      if (c.axis < 0)
        p.s.setConstant(x);
      else
        p.s[c.axis] = x;
      break;
    case Kind::kLag:
      p.tau[c.axis] = mode_ == Mode::kFrozen ? 1.0 / x : x;
      break;
    case Kind::kFriction:
      p.friction[c.axis] = x;
      break;
    case Kind::kSecant:
      p.secant[c.axis] = x;
      break;
    case Kind::kSlope:
      p.slope[c.axis] = x;
      if (mode_ == Mode::kFrozen) p.secant[c.axis] = x;
      break;
  }
}

VectorXd RobustCoordinates::Corner(long c) const {
  VectorXd u(size());
  for (int k = 0; k < size(); ++k) u[k] = (c >> k) & 1L ? 1.0 : 0.0;
  return u;
}

RobustPoint RobustCoordinates::Frozen(const VectorXd& u) const {
  RobustPoint p = Base();
  for (int k = 0; k < size(); ++k) Apply(coords_[static_cast<std::size_t>(k)], u[k], p);
  return p;
}

bool RobustCoordinates::AtVanishingLag(const VectorXd& u) const {
  for (int k = 0; k < size(); ++k)
    if (coords_[static_cast<std::size_t>(k)].vanishing && u[k] <= 0.0) return true;
  return false;
}

VectorXd RobustCoordinates::WithVanishingLag(const VectorXd& u, VectorXd tau) const {
  for (int k = 0; k < size(); ++k) {
    const Coordinate& c = coords_[static_cast<std::size_t>(k)];
    if (c.vanishing && u[k] <= 0.0) tau[c.axis] = std::numeric_limits<double>::infinity();
  }
  return tau;
}

double RobustCoordinates::SplitPoint(int k, double a, double b) const {
  const Coordinate& c = coords_[static_cast<std::size_t>(k)];
  const double mid = 0.5 * (a + b);
  if (c.kind != Kind::kLag || c.log || !(c.lo > 0.0)) return mid;
  const double ta = c.lo + a * (c.hi - c.lo), tb = c.lo + b * (c.hi - c.lo);
  const double u = (std::sqrt(ta * tb) - c.lo) / (c.hi - c.lo);
  return u > a && u < b ? u : mid;
}

RobustBox RobustCoordinates::SubBox(const VectorXd& lo, const VectorXd& hi) const {
  RobustBox b = box_;
  std::vector<bool> comp_seen(static_cast<std::size_t>(box_.n()), false);
  for (int k = 0; k < size(); ++k) {
    const Coordinate& c = coords_[static_cast<std::size_t>(k)];
    const double a = c.lo + lo[k] * (c.hi - c.lo), z = c.lo + hi[k] * (c.hi - c.lo);
    switch (c.kind) {
      case Kind::kScale:
        if (c.axis < 0) {
          b.s_lo.setConstant(a);
          b.s_hi.setConstant(z);
        } else {
          b.s_lo[c.axis] = a;
          b.s_hi[c.axis] = z;
        }
        break;
      case Kind::kLag:  // τ ∈ [a, z] (kVertices)
        b.T_lo[c.axis] = 1.0 / z;
        b.T_hi[c.axis] = 1.0 / a;
        break;
      case Kind::kFriction:
        b.friction_lo[c.axis] = a;
        b.friction_hi[c.axis] = z;
        break;
      case Kind::kSecant:
      case Kind::kSlope: {
        const std::size_t i = static_cast<std::size_t>(c.axis);
        b.compensation_lo[c.axis] = comp_seen[i] ? std::min(b.compensation_lo[c.axis], a) : a;
        b.compensation_hi[c.axis] = comp_seen[i] ? std::max(b.compensation_hi[c.axis], z) : z;
        comp_seen[i] = true;
        break;
      }
    }
  }
  return b;
}

std::vector<RobustPoint> RobustCoordinates::Vertices() const {
  std::vector<RobustPoint> v;
  const long count = 1L << size();
  v.reserve(static_cast<std::size_t>(count));
  for (long c = 0; c < count; ++c) v.push_back(Frozen(Corner(c)));
  return v;
}

}  // namespace adrcert::internal
