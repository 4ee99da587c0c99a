#pragma once
/// @file loop_model.h
/// The nonlinear parts of the loop of docs/theory.md §1: the plant's known dynamics h(x1, x2),
/// the compensation h_u = h1(ẑ1, ẑ2) + h2(xd, xd') (eq:general:known dynamics
/// compensation) and the unknown disturbance q(x1, x2, u, t). A general callback interface
/// for library users, each function with its Jacobians (the bounds of docs/theory.md §8 need
/// them), and the scenario's models (the paper's friction, sine/constant/sum q).

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <vector>

namespace adrcert {

/// f(a, b): Rⁿ × Rⁿ → Rⁿ. `value` writes n entries to out; `jacobian` writes the n×n
/// matrices ∂f/∂a and ∂f/∂b. An empty `value` means f ≡ 0.
struct StateFunction {
  std::function<void(const double* a, const double* b, double* out)> value;
  std::function<void(const double* a, const double* b, Eigen::MatrixXd& da, Eigen::MatrixXd& db)>
      jacobian;
  /// A bound on |∂f/∂a| + |∂f/∂b| over every argument [1/s when f is a rate]: the
  /// stiffness it adds to the loop, for the simulator's work estimate (0: not stiff).
  double max_slope = 0.0;
  [[nodiscard]] explicit operator bool() const { return static_cast<bool>(value); }
};

/// q(x1, x2, u, t): the unknown disturbance, with ∂q/∂x1, ∂q/∂x2, ∂q/∂u (n×n) and ∂q/∂t.
struct DisturbanceFunction {
  std::function<void(const double* x1, const double* x2, const double* u, double t, double* out)>
      value;
  std::function<void(const double* x1, const double* x2, const double* u, double t,
                     Eigen::MatrixXd& dx1, Eigen::MatrixXd& dx2, Eigen::MatrixXd& du,
                     Eigen::VectorXd& dt)>
      jacobian;
  /// Its highest angular frequency [rad/s], for the simulator's work estimate (0: none).
  double max_frequency = 0.0;
  [[nodiscard]] explicit operator bool() const { return static_cast<bool>(value); }
};

struct LoopModel {
  StateFunction h;        ///< plant's known dynamics h(x1, x2) (e.g. friction); empty: 0.
  StateFunction h1;       ///< compensation term h1(ẑ1, ẑ2) ("estimate"); empty: 0.
  StateFunction h2;       ///< compensation term h2(xd, xd') ("reference"); empty: 0.
  DisturbanceFunction q;  ///< unknown disturbance; empty: 0.
};

/// Which way the Coulomb friction model of docs/theory.md §9 points.
enum class FrictionSign {
  kOpposesMotion,  ///< −fc·tanh(ft·b): friction, the physical model (the default).
  kPaperPrinted,   ///< +fc·tanh(ft·b): the paper's printed sign (pushes along the motion, an
                   ///< anti-damping of slope fc·ft); only to reproduce the paper's plant.
};

/// The Coulomb friction model ∓fc·tanh(ft·b) of docs/theory.md §9 as a function of its second
/// argument, per axis (fc ≥ 0 the Coulomb level, ft > 0 the steepness).
StateFunction FrictionFunction(const Eigen::VectorXd& fc, double ft,
                               FrictionSign sign = FrictionSign::kOpposesMotion);

/// q(t) = Σ_j a_j ⊙ sin(ω_j t + φ_j) (per axis, element-wise); a constant is ω = 0, φ = π/2.
struct SineComponent {
  Eigen::VectorXd amplitude, omega, phase;
};
DisturbanceFunction SumOfSines(std::vector<SineComponent> components);

}  // namespace adrcert
