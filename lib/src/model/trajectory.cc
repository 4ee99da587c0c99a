#include "adrcert/model/trajectory.h"

#include <algorithm>
#include <cmath>

#include "adrcert/model/valid_ranges.h"
#include "common/check.h"

namespace adrcert {

namespace {
// s(τ) = 35τ⁴ − 84τ⁵ + 70τ⁶ − 20τ⁷ and its derivatives in τ.
void Poly7(double tau, double out[4]) {
  const double t2 = tau * tau, t3 = t2 * tau, t4 = t3 * tau, t5 = t4 * tau, t6 = t5 * tau,
               t7 = t6 * tau;
  out[0] = 35 * t4 - 84 * t5 + 70 * t6 - 20 * t7;
  out[1] = 140 * t3 - 420 * t4 + 420 * t5 - 140 * t6;
  out[2] = 420 * t2 - 1680 * t3 + 2100 * t4 - 840 * t5;
  out[3] = 840 * tau - 5040 * t2 + 8400 * t3 - 4200 * t4;
}

// sup over τ ∈ [0, 1] of |s^(k)(τ)|, by dense sampling refined with golden section around
// the best sample (the polynomials are smooth; 1e-12 accuracy).
double Poly7Sup(int k) {
  double best = 0.0, at = 0.0;
  for (int i = 0; i <= 2000; ++i) {
    double v[4];
    Poly7(i / 2000.0, v);
    if (std::abs(v[k]) > best) {
      best = std::abs(v[k]);
      at = i / 2000.0;
    }
  }
  double a = std::max(0.0, at - 1e-3), b = std::min(1.0, at + 1e-3);
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int it = 0; it < 80; ++it) {
    const double c = b - g * (b - a), d = a + g * (b - a);
    double vc[4], vd[4];
    Poly7(c, vc);
    Poly7(d, vd);
    if (std::abs(vc[k]) > std::abs(vd[k]))
      b = d;
    else
      a = c;
  }
  double v[4];
  Poly7(0.5 * (a + b), v);
  return std::max(best, std::abs(v[k]));
}
}  // namespace

Trajectory::Trajectory(std::vector<AxisTrajectory> axes) : axes_(std::move(axes)) {}

void Trajectory::Evaluate(double t, std::array<double*, 4> d) const {
  for (int i = 0; i < n(); ++i) {
    const AxisTrajectory& a = axes_[i];
    switch (a.type) {
      case AxisTrajectory::Type::kSine: {
        const double s = std::sin(a.omega * t), c = std::cos(a.omega * t), w = a.omega;
        d[0][i] = a.amplitude * s;
        d[1][i] = a.amplitude * w * c;
        d[2][i] = -a.amplitude * w * w * s;
        d[3][i] = -a.amplitude * w * w * w * c;
        break;
      }
      case AxisTrajectory::Type::kConstant:
        d[0][i] = a.amplitude;
        d[1][i] = d[2][i] = d[3][i] = 0.0;
        break;
      case AxisTrajectory::Type::kRestToRest: {
        const double tau = std::clamp((t - a.start) / a.duration, 0.0, 1.0);
        double s[4];
        Poly7(tau, s);
        const bool moving = t > a.start && t < a.start + a.duration;
        const double span = a.to - a.from;
        d[0][i] = a.from + span * s[0];
        double scale = 1.0;
        for (int k = 1; k < 4; ++k) {
          scale /= a.duration;
          d[k][i] = moving ? span * s[k] * scale : 0.0;
        }
        break;
      }
    }
  }
}

void Trajectory::Position(double t, double* xd) const {
  for (int i = 0; i < n(); ++i) {
    const AxisTrajectory& a = axes_[i];
    switch (a.type) {
      case AxisTrajectory::Type::kSine:
        xd[i] = a.amplitude * std::sin(a.omega * t);
        break;
      case AxisTrajectory::Type::kConstant:
        xd[i] = a.amplitude;
        break;
      case AxisTrajectory::Type::kRestToRest: {
        double s[4];
        Poly7(std::clamp((t - a.start) / a.duration, 0.0, 1.0), s);
        xd[i] = a.from + (a.to - a.from) * s[0];
        break;
      }
    }
  }
}

Eigen::VectorXd Trajectory::Derivative(double t, int k) const {
  Eigen::VectorXd v[4];
  for (auto& x : v) x.resize(n());
  Evaluate(t, {v[0].data(), v[1].data(), v[2].data(), v[3].data()});
  return v[k];
}

std::array<double, 4> Trajectory::Bounds() const {
  std::array<double, 4> b{0, 0, 0, 0};
  static const double kPolySup[4] = {1.0, Poly7Sup(1), Poly7Sup(2), Poly7Sup(3)};
  for (const AxisTrajectory& a : axes_) {
    double s[4] = {0.0, 0.0, 0.0, 0.0};
    switch (a.type) {
      case AxisTrajectory::Type::kSine:
        for (int k = 0; k < 4; ++k) s[k] = std::abs(a.amplitude) * std::pow(a.omega, k);
        break;
      case AxisTrajectory::Type::kConstant:
        s[0] = std::abs(a.amplitude);
        s[1] = s[2] = s[3] = 0.0;
        break;
      case AxisTrajectory::Type::kRestToRest: {
        s[0] = std::max(std::abs(a.from), std::abs(a.to));
        const double span = std::abs(a.to - a.from);
        for (int k = 1; k < 4; ++k) s[k] = span * kPolySup[k] / std::pow(a.duration, k);
        break;
      }
    }
    for (int k = 0; k < 4; ++k) b[k] += s[k] * s[k];
  }
  for (double& x : b) x = std::sqrt(x);
  return b;
}

void ValidateTrajectory(const Trajectory& tr, int n, const char* field) {
  const std::string f(field);
  if (tr.n() != n)
    internal::Fail(f, "a trajectory for " + std::to_string(tr.n()) + " axes",
                   "one per axis of the plant (" + std::to_string(n) + ")");
  for (int i = 0; i < n; ++i) {
    const AxisTrajectory& a = tr.axes()[i];
    auto check = [&](double x, const char* name, NumberRule rule) {
      internal::CheckRange(x, f + "." + name + "[" + std::to_string(i) + "]", rule);
    };
    switch (a.type) {
      case AxisTrajectory::Type::kSine:
        check(a.omega, "omega", ranges::kFrequency);
        [[fallthrough]];
      case AxisTrajectory::Type::kConstant:
        check(a.amplitude, "amplitude", ranges::kAmplitude);
        break;
      case AxisTrajectory::Type::kRestToRest:
        check(a.from, "from", ranges::kAmplitude);
        check(a.to, "to", ranges::kAmplitude);
        check(a.start, "start", ranges::kStartTime);
        check(a.duration, "duration", ranges::kDuration);
        break;
    }
  }
}

}  // namespace adrcert
