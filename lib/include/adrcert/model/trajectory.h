#pragma once
/// @file trajectory.h
/// Reference trajectories xd(t) with exact derivatives up to the third (the analysis needs
/// xd''', docs/theory.md §8) and their bounds x_b0 … x_b3 (the paper's Assumption 1).

#include <Eigen/Core>
#include <array>
#include <vector>

namespace adrcert {

/// One axis's reference.
struct AxisTrajectory {
  enum class Type {
    kSine,        ///< amplitude · sin(omega · t).
    kConstant,    ///< amplitude.
    kRestToRest,  ///< from → to over [start, start + duration] along the C³ 7th-order
                  ///< polynomial s(τ) = 35τ⁴ − 84τ⁵ + 70τ⁶ − 20τ⁷ (zero velocity,
                  ///< acceleration and jerk at both ends); constant outside.
  };
  Type type = Type::kSine;
  double amplitude = 1.0, omega = 10.0;                      // sine / constant
  double from = 0.0, to = 1.0, start = 0.0, duration = 1.0;  // rest-to-rest
};

/// A per-axis reference trajectory.
class Trajectory {
 public:
  Trajectory() = default;
  explicit Trajectory(std::vector<AxisTrajectory> axes);
  [[nodiscard]] int n() const { return static_cast<int>(axes_.size()); }
  [[nodiscard]] const std::vector<AxisTrajectory>& axes() const { return axes_; }

  /// d[k][i] = k-th derivative of xd_i at t, k = 0 … 3.
  void Evaluate(double t, std::array<double*, 4> d) const;
  /// xd(t) only (one trigonometric call per sine axis): the hot path of the simulator.
  void Position(double t, double* xd) const;
  /// Convenience: the k-th derivative at t as a vector.
  [[nodiscard]] Eigen::VectorXd Derivative(double t, int k) const;

  /// x_bk: bounds on ‖xd^(k)(t)‖₂ over all t, k = 0 … 3 (exact per axis — the suprema of
  /// |xd_i^(k)| — combined over axes as the 2-norm of the per-axis suprema, an upper bound
  /// of the sup of the norm).
  [[nodiscard]] std::array<double, 4> Bounds() const;

 private:
  std::vector<AxisTrajectory> axes_;
};

/// @throws std::invalid_argument naming `field` if an axis has a non-finite parameter, a
///         negative frequency, or a non-positive rest-to-rest duration.
void ValidateTrajectory(const Trajectory& trajectory, int n, const char* field = "trajectory");

}  // namespace adrcert
