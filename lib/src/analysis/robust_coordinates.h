#pragma once
// Internal: the coordinates of a RobustBox (the parameters with lo < hi) and the map from
// the unit cube to parameter points. Not installed.
//
// kFrozen (the exact, time-invariant analysis): one coordinate per uncertain s (one for
// all axes when s_common), per axis T on a log scale over [T_lo, T_hi] (T_lo = 0 is
// represented by kVanishingLagRatio·T_hi, and the corner u = 0 also stands for the T → 0
// limit), the plant friction slope, and the compensation slope (secant = slope: a frozen
// linearization). kVertices (the common-V certificate): s, then τ = T⁻¹ with the vertices
// {1/T_hi, 1/T_lo} (only 1/T_hi when T_lo = 0: larger τ is harmless for a ũ-decoupled V),
// the plant friction slope, the compensation secant and its slope as separate coordinates
// (they vary independently in time).

#include <Eigen/Core>
#include <vector>

#include "adrcert/analysis/robust_loop.h"

namespace adrcert::internal {

inline constexpr double kVanishingLagRatio = 1e-6;

class RobustCoordinates {
 public:
  enum class Mode { kFrozen, kVertices };
  RobustCoordinates(const RobustBox& box, Mode mode);

  [[nodiscard]] int size() const { return static_cast<int>(coords_.size()); }
  /// The unit point of corner c (bit k of c: coordinate k at its upper end).
  [[nodiscard]] Eigen::VectorXd Corner(long c) const;
  /// The parameters at the unit point u (kFrozen: secant = slope).
  [[nodiscard]] RobustPoint Frozen(const Eigen::VectorXd& u) const;
  /// Some lag coordinate with T_lo = 0 sits at u = 0 (the T → 0 limit is checked too).
  [[nodiscard]] bool AtVanishingLag(const Eigen::VectorXd& u) const;
  /// tau with +∞ on the axes whose vanishing lag sits at 0 in u (for reports).
  [[nodiscard]] Eigen::VectorXd WithVanishingLag(const Eigen::VectorXd& u,
                                                 Eigen::VectorXd tau) const;
  /// The box of the unit sub-cube [lo, hi] (kVertices): each coordinate's range narrowed;
  /// the lag's τ range back as T = 1/τ; the compensation range the hull of the secant's and
  /// the slope's (a superset where they differ).
  [[nodiscard]] RobustBox SubBox(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) const;
  /// Where to split coordinate k's unit range [a, b]: the midpoint, or for a lag (τ, which
  /// spans decades) the unit point of the geometric mean of its τ range.
  [[nodiscard]] double SplitPoint(int k, double a, double b) const;
  /// Every vertex of the box (kVertices).
  [[nodiscard]] std::vector<RobustPoint> Vertices() const;

 private:
  enum class Kind { kScale, kLag, kFriction, kSecant, kSlope };
  struct Coordinate {
    Kind kind;
    int axis;  // −1: every axis (a common s)
    double lo, hi;
    bool log = false;
    bool vanishing = false;  // kLag with T_lo = 0
  };
  RobustPoint Base() const;
  void Apply(const Coordinate& c, double u, RobustPoint& p) const;

  const RobustBox& box_;
  Mode mode_;
  std::vector<Coordinate> coords_;
};

}  // namespace adrcert::internal
