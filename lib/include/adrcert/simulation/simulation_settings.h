#pragma once
/// @file simulation_settings.h
/// How the closed loop is simulated: the scenario's `simulation` object (INTERFACES.md).

#include <Eigen/Core>
#include <array>

#include "adrcert/model/fields.h"

namespace adrcert {

struct SimulationSettings {
  enum class Mode { kContinuous, kSampled };
  enum class Discretization { kZeroOrderHold, kForwardEuler };
  static constexpr std::array<EnumName<Mode>, 2> kModeNames{
      {{Mode::kContinuous, "continuous"}, {Mode::kSampled, "sampled"}}};
  static constexpr std::array<EnumName<Discretization>, 2> kDiscretizationNames{
      {{Discretization::kZeroOrderHold, "zoh"}, {Discretization::kForwardEuler, "euler"}}};

  double t_final = 20.0;          ///< "t_final" [s], > 0.
  Mode mode = Mode::kContinuous;  ///< "mode": "continuous" or "sampled".
  double rtol = 1e-8;        ///< "rtol": continuous mode's relative error tolerance, in (0, 0.1].
  double atol = 1e-10;       ///< "atol": its absolute tolerance, > 0.
  double sample_rate = 1e4;  ///< "sample_rate" [Hz], > 0 (sampled mode).
  /// "observer": "zoh" (exact zero-order-hold discretization) or "euler" (forward Euler).
  Discretization observer = Discretization::kZeroOrderHold;
  bool delay = false;          ///< "delay": one-sample computation delay of v.
  int encoder_bits = 0;        ///< "encoder_bits": quantize x1 to 2π/2^bits; 0 = none.
  double noise_std = 0.0;      ///< "noise_std": Gaussian measurement noise on x1 [rad].
  unsigned seed = 1;           ///< "seed" of the noise generator.
  int substeps = 1;            ///< "substeps": RK4 steps of the plant per sample.
  double output_rate = 100.0;  ///< "output_rate" [Hz] of the CSV time series.
  /// "divergence_threshold": the run is "diverged" once an entry of the bandwidth-normalized
  /// state [x1, x2/ω, ‖B‖u/ω², ẑ1, ẑ2/ω, ẑ3/ω²] exceeds this times max(1, x_b0, |x1(0)|,
  /// |ẑ1(0)|), or any entry is not finite.
  double divergence_threshold = 1e8;
  /// "initial": state per axis; all default to zeros.
  Eigen::VectorXd x1, x2, u, z1, z2, z3;

  /// The field list (model/fields.h): names, and the values each field accepts.
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("t_final", &t_final, NumberRule::Positive());
    a->Visit("mode", &mode, kModeNames);
    a->Visit("rtol", &rtol, NumberRule::OpenClosed(0.0, 0.1));
    a->Visit("atol", &atol, NumberRule::Positive());
    a->Visit("sample_rate", &sample_rate, NumberRule::Positive());
    a->Visit("observer", &observer, kDiscretizationNames);
    a->Visit("delay", &delay);
    a->Visit("encoder_bits", &encoder_bits, IntegerRule{0, 62});
    a->Visit("noise_std", &noise_std, NumberRule::NonNegative());
    a->Visit("seed", &seed, IntegerRule{0, 4294967295LL});
    a->Visit("substeps", &substeps, IntegerRule{1, 1000});
    a->Visit("output_rate", &output_rate, NumberRule::Positive());
    a->Visit("divergence_threshold", &divergence_threshold, NumberRule::Positive());
    a->Nested("initial", [this](auto* b) {
      constexpr NumberRule kAny = NumberRule::Finite();
      b->Visit("x1", &x1, kAny);
      b->Visit("x2", &x2, kAny);
      b->Visit("u", &u, kAny);
      b->Visit("z1", &z1, kAny);
      b->Visit("z2", &z2, kAny);
      b->Visit("z3", &z3, kAny);
    });
  }
};

}  // namespace adrcert
