#include "adrcert/model/gains.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "adrcert/model/valid_ranges.h"
#include "common/check.h"

namespace adrcert {

using internal::Fail;
using internal::Num;

ScaledGains BandwidthGains(int n, double omega, double kappa) {
  ScaledGains g;
  g.omega = omega;
  g.kappa = kappa;
  g.k1 = Eigen::VectorXd::Constant(n, 3.0);
  g.k2 = Eigen::VectorXd::Constant(n, 3.0);
  g.k3 = Eigen::VectorXd::Constant(n, 1.0);
  g.kp = Eigen::VectorXd::Constant(n, 1.0);
  g.kd = Eigen::VectorXd::Constant(n, 2.0);
  return g;
}

// (eq:design:scaled_gains), docs/theory.md §4.
PhysicalGains ToPhysical(const ScaledGains& g) {
  const double w = g.omega, cw = g.kappa * g.omega;
  return {g.kp * (cw * cw), g.kd * cw, g.k1 * w, g.k2 * (w * w), g.k3 * (w * w * w)};
}

PhysicalGains GainsRadius(const PhysicalGains& g) {
  constexpr double u = 1.1102230246251565e-16, gamma6 = 2.0 * 6.0 * u / (1.0 - 6.0 * u);
  // The radius is formed with one rounding more (a product): inflated by 1 + 4u.
  const auto r = [](const Eigen::VectorXd& v) -> Eigen::VectorXd {
    return v.cwiseAbs() * (gamma6 * (1.0 + 4.0 * u));
  };
  return {r(g.Kp), r(g.Kd), r(g.K1), r(g.K2), r(g.K3)};
}

ScaledGains ToScaled(const PhysicalGains& g, double omega, double kappa) {
  internal::CheckPositive(omega, "gains.omega");
  internal::CheckPositive(kappa, "gains.kappa");
  const double w = omega, cw = kappa * omega;
  ScaledGains s;
  s.omega = omega;
  s.kappa = kappa;
  s.k1 = g.K1 / w;
  s.k2 = g.K2 / (w * w);
  s.k3 = g.K3 / (w * w * w);
  s.kp = g.Kp / (cw * cw);
  s.kd = g.Kd / cw;
  return s;
}

ScalingChoice DefaultScaling(const PhysicalGains& g) {
  const double omega = g.K1.maxCoeff() / 3.0;
  const double kappa = (g.Kd.maxCoeff() / 2.0) / omega;
  return {omega, kappa};
}

namespace {

std::string Axis(const char* field, const char* name, int i) {
  return std::string(field) + "." + name + "[" + std::to_string(i) + "]";
}

// Routh–Hurwitz for s³ + a s² + b s + c and s² + d s + p, per axis.
void CheckPolynomials(const Eigen::VectorXd& a, const Eigen::VectorXd& b, const Eigen::VectorXd& c,
                      const Eigen::VectorXd& p, const Eigen::VectorXd& d, const char* field,
                      const char* names[5]) {
  for (int i = 0; i < a.size(); ++i) {
    const Eigen::Vector3d ob(a[i], b[i], c[i]);
    for (int k = 0; k < 3; ++k)
      if (!(ob[k] > 0.0))
        Fail(Axis(field, names[k], i), Num(ob[k]),
             "a positive gain (the observer polynomial must be Hurwitz)");
    if (!(a[i] * b[i] > c[i]))
      Fail(std::string(field) + "." + names[0] + "," + names[1] + "," + names[2] + "[" +
               std::to_string(i) + "]",
           std::string("(")
               .append(Num(a[i]))
               .append(", ")
               .append(Num(b[i]))
               .append(", ")
               .append(Num(c[i]))
               .append(")"),
           "K1*K2 > K3 (Routh condition for a Hurwitz observer polynomial)");
    if (!(p[i] > 0.0))
      Fail(Axis(field, names[3], i), Num(p[i]),
           "a positive gain (the controller polynomial must be Hurwitz)");
    if (!(d[i] > 0.0))
      Fail(Axis(field, names[4], i), Num(d[i]),
           "a positive gain (the controller polynomial must be Hurwitz)");
  }
}

// The paper's certificate solves H_c P + P H_cᵀ = −Q and H_o P + P H_oᵀ = −Q (docs/theory.md §6)
// for the block companion matrices of all axes; Bartels–Stewart refuses them once two
// eigenvalues sum to within 1e3·ε·‖H‖_F of 0 (numerics/lyapunov.h). Gains with a root
// that slow next to their size are refused here, naming the field, with a factor 10 to
// spare: every gain accepted can be certified. |λi + λj| ≥ 2·min|Re λ| for roots in the
// left half-plane. `slowest[i]` is min|Re λ| of axis i, `gains[i]` its gains as text.
void CheckLyapunovSolvable(const std::vector<double>& slowest, double norm_f,
                           const std::string& field, const std::vector<std::string>& gains) {
  const double floor = 1e4 * std::numeric_limits<double>::epsilon() * norm_f;
  for (std::size_t i = 0; i < slowest.size(); ++i) {
    if (2.0 * slowest[i] > floor) continue;
    // (append, not operator+ on a temporary: GCC 12's -Wrestrict misfires on that)
    const std::string axis =
        slowest.size() > 1 ? std::string("[").append(std::to_string(i)).append("]") : "";
    Fail(std::string(field).append(axis), gains[i],
         std::string("gains whose slowest root (")
             .append(Num(-slowest[i]))
             .append(") is at least ")
             .append(Num(floor / 2.0))
             .append(" in size (5e3 eps times the gains' size ")
             .append(Num(norm_f))
             .append("): slower, the certificate's Lyapunov equation is singular in double "
                     "precision"));
  }
}

// "[x, y, …]" of the gains as printed in messages.
std::string GainsText(std::initializer_list<double> values) {
  std::string t = "[";
  for (const double v : values) t.append(t.size() > 1 ? ", " : "").append(Num(v));
  return t.append("]");
}

// The slowest roots of s² + d s + p (closed form) and s³ + a s² + b s + c (companion
// eigenvalues) per axis, and the Frobenius norms of the block companion matrices H_c, H_o
// (analysis/error_dynamics.h).
void CheckCertificateConditioning(const ScaledGains& g, const char* field) {
  const Eigen::Index n = g.kp.size();
  std::vector<double> sc, so;
  std::vector<std::string> tc, to;
  double nc = static_cast<double>(n), no = 2.0 * static_cast<double>(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    // Real roots: the small one accurately as 2p / (d + sqrt(d² − 4p)); complex: Re = −d/2.
    const double disc = g.kd[i] * g.kd[i] - 4.0 * g.kp[i];
    sc.push_back(disc >= 0.0 ? 2.0 * g.kp[i] / (g.kd[i] + std::sqrt(disc)) : 0.5 * g.kd[i]);
    Eigen::Matrix3d O;
    O << -g.k1[i], 1, 0, -g.k2[i], 0, 1, -g.k3[i], 0, 0;
    so.push_back(Eigen::EigenSolver<Eigen::Matrix3d>(O, false).eigenvalues().real().cwiseAbs().minCoeff());
    nc += g.kp[i] * g.kp[i] + g.kd[i] * g.kd[i];
    no += g.k1[i] * g.k1[i] + g.k2[i] * g.k2[i] + g.k3[i] * g.k3[i];
    tc.push_back(GainsText({g.kp[i], g.kd[i]}));
    to.push_back(GainsText({g.k1[i], g.k2[i], g.k3[i]}));
  }
  CheckLyapunovSolvable(sc, std::sqrt(nc), std::string(field) + ".controller", tc);
  CheckLyapunovSolvable(so, std::sqrt(no), std::string(field) + ".observer", to);
}

}  // namespace

void ValidateGains(const ScaledGains& g, int n, const char* field) {
  const std::string f(field);
  internal::CheckRange(g.omega, f + ".omega", ranges::kOmega);
  internal::CheckRange(g.kappa, f + ".kappa", ranges::kKappa);
  // Scaled gains are indexed as observer[k] / controller[k]; axis i in brackets after.
  const char* names[5] = {"observer[0]", "observer[1]", "observer[2]", "controller[0]",
                          "controller[1]"};
  const Eigen::VectorXd* v[5] = {&g.k1, &g.k2, &g.k3, &g.kp, &g.kd};
  for (int k = 0; k < 5; ++k) internal::CheckVectorSize(*v[k], n, f + "." + names[k]);
  CheckPolynomials(g.k1, g.k2, g.k3, g.kp, g.kd, field, names);
  // With ω, κ and K̄ in their ranges the physical gains K̄3 ω³, K̄p (κω)² are normal
  // doubles far from overflow (model/valid_ranges.h).
  for (int k = 0; k < 5; ++k)
    internal::CheckVectorRange(*v[k], f + "." + names[k], ranges::kScaledGain);
  CheckCertificateConditioning(g, field);
}

void ValidateGains(const PhysicalGains& g, int n, const char* field) {
  const std::string f(field);
  internal::CheckVectorSize(g.Kp, n, f + ".Kp");
  internal::CheckVectorSize(g.Kd, n, f + ".Kd");
  internal::CheckVectorSize(g.K1, n, f + ".K1");
  internal::CheckVectorSize(g.K2, n, f + ".K2");
  internal::CheckVectorSize(g.K3, n, f + ".K3");
  const char* names[5] = {"K1", "K2", "K3", "Kp", "Kd"};
  CheckPolynomials(g.K1, g.K2, g.K3, g.Kp, g.Kd, field, names);
  const Eigen::VectorXd* v[5] = {&g.K1, &g.K2, &g.K3, &g.Kp, &g.Kd};
  for (int k = 0; k < 5; ++k)
    internal::CheckVectorRange(*v[k], f + "." + names[k], ranges::kPhysicalGain);
}

PhysicalGains AxisGains(const PhysicalGains& g, int i) {
  PhysicalGains a;
  for (auto [dst, src] : {std::pair{&a.Kp, &g.Kp}, std::pair{&a.Kd, &g.Kd}, std::pair{&a.K1, &g.K1},
                          std::pair{&a.K2, &g.K2}, std::pair{&a.K3, &g.K3}})
    *dst = Eigen::VectorXd::Constant(1, (*src)[i]);
  return a;
}

}  // namespace adrcert
