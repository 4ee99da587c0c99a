#pragma once
/// @file simulation_settings.h
/// How the closed loop is simulated: the scenario's `simulation` object (docs/json.md).

#include <Eigen/Core>
#include <array>
#include <cmath>

#include "adrcert/common/fields.h"
#include "adrcert/model/valid_ranges.h"

namespace adrcert {

/// How the sampled loop's observer is discretized (docs/theory.md §10): the simulator's and
/// the analyses' (analysis/sampled_loop.h) one description.
enum class ObserverDiscretization {
  kZeroOrderHold,  ///< exact: exp([A_o L e2; 0 0 0]·h) (Van Loan's block form).
  kForwardEuler,   ///< Φ = I + h A_o, Γy = h L, Γw = h e2.
};

struct SimulationSettings {
  enum class Mode { kContinuous, kSampled };
  using Discretization = ObserverDiscretization;
  static constexpr std::array<EnumName<Mode>, 2> kModeNames{
      {{Mode::kContinuous, "continuous"}, {Mode::kSampled, "sampled"}}};
  static constexpr std::array<EnumName<Discretization>, 2> kDiscretizationNames{
      {{Discretization::kZeroOrderHold, "zoh"}, {Discretization::kForwardEuler, "euler"}}};

  // Valid ranges: model/valid_ranges.h (the rules in Serialize below).
  double t_final = 20.0;          ///< "t_final" [s], 1e-6 … 1e6.
  Mode mode = Mode::kContinuous;  ///< "mode": "continuous" or "sampled".
  double rtol = 1e-8;             ///< "rtol": continuous mode's relative tolerance, 1e-13 … 0.1.
  double atol = 1e-10;            ///< "atol": its absolute tolerance, 1e-20 … 1e20.
  double sample_rate = 1e4;       ///< "sample_rate" [Hz], 1e-3 … 1e8 (sampled mode).
  /// "observer": "zoh" (exact zero-order-hold discretization) or "euler" (forward Euler).
  Discretization observer = Discretization::kZeroOrderHold;
  bool delay = false;  ///< "delay": one-sample computation delay of v.
  /// "encoder_bits": an encoder of 2^bits counts per revolution, x1 in radians: the sampled
  /// measurement of x1 is rounded to a multiple of 2π/2^bits; 0 (default) = no quantization;
  /// 1 … 62.
  int encoder_bits = 0;
  /// The quantization step 2π/2^bits [rad] (0 without quantization).
  [[nodiscard]] double encoder_step() const {
    return encoder_bits > 0 ? 2.0 * M_PI / std::ldexp(1.0, encoder_bits) : 0.0;
  }
  double noise_std = 0.0;      ///< "noise_std": Gaussian noise on the measured x1 [rad], ≥ 0.
  unsigned seed = 1;           ///< "seed" of the noise generator, 0 … 2^32 − 1.
  int substeps = 1;            ///< "substeps": RK4 steps of the plant per sample, 1 … 1000.
  double output_rate = 100.0;  ///< "output_rate" [Hz] of the CSV time series, 1e-6 … 1e7.
  /// "divergence_threshold": the run is "diverged" once an entry of the bandwidth-normalized
  /// state [x1, x2/ω, ‖B‖u/ω², ẑ1, ẑ2/ω, ẑ3/ω²] exceeds this times max(1, x_b0, |x1(0)|,
  /// |ẑ1(0)|), or any entry is not finite.
  double divergence_threshold = 1e8;
  /// "initial": state per axis; all default to zeros.
  Eigen::VectorXd x1, x2, u, z1, z2, z3;

  /// The field list (model/fields.h): names, and the values each field accepts.
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("t_final", &t_final, ranges::kDuration);
    a->Visit("mode", &mode, kModeNames);
    a->Visit("rtol", &rtol, ranges::kRelativeTolerance);
    a->Visit("atol", &atol, ranges::kAbsoluteTolerance);
    a->Visit("sample_rate", &sample_rate, ranges::kSampleRate);
    a->Visit("observer", &observer, kDiscretizationNames);
    a->Visit("delay", &delay);
    a->Visit("encoder_bits", &encoder_bits, IntegerRule{0, 62});
    a->Visit("noise_std", &noise_std, ranges::kLevel);
    a->Visit("seed", &seed, IntegerRule{0, 4294967295LL});
    a->Visit("substeps", &substeps, IntegerRule{1, 1000});
    a->Visit("output_rate", &output_rate, ranges::kOutputRate);
    a->Visit("divergence_threshold", &divergence_threshold, ranges::kDivergenceThreshold);
    a->Nested("initial", [this](auto* b) {
      constexpr NumberRule kAny = ranges::kAmplitude;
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
