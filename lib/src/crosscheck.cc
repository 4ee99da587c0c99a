#include "adrcert/crosscheck.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlopt.hpp>

#include "adrcert/exact_stability.h"
#include "nlopt_run.h"

namespace adrcert {

using Eigen::VectorXd;

CertifiedBounds ComputeCertifiedBounds(const Scenario& s, bool tune_for_bound) {
  CertifiedBounds out;
  out.inputs = DeriveBoundInputs(s);
  if (s.compensation.w_c != DisturbanceCompensation::kObserver || !s.plant.model_matches())
    return out;
  out.certificate = SearchCertificate(s.plant, s.scaled);
  if (!out.certificate.certified) return out;
  out.margin_bounds = ComputeLyapunovBounds(s.plant, s.scaled, out.certificate.Pc,
                                            out.certificate.Po, 1.0, out.inputs);
  if (tune_for_bound)
    out.tuned = TuneCertificateForBound(s.plant, s.scaled, out.certificate.Pc, out.certificate.Po,
                                        out.inputs);
  for (const LyapunovBounds* b : {&out.margin_bounds, &out.tuned.bounds}) {
    if (!b->valid || (b == &out.tuned.bounds && !out.tuned.found)) continue;
    out.ultimate_zeta = std::min(out.ultimate_zeta.value_or(1e300), b->ultimate_zeta);
    out.paper_ultimate_zeta =
        std::min(out.paper_ultimate_zeta.value_or(1e300), b->paper_ultimate_zeta);
    out.ultimate_e1 =
        out.ultimate_e1 ? VectorXd(out.ultimate_e1->cwiseMin(b->ultimate_e1)) : b->ultimate_e1;
  }
  return out;
}

CrosscheckResult Crosscheck(const Scenario& s, bool worst_case) {
  CrosscheckResult out;
  out.lyapunov = ComputeCertifiedBounds(s);
  out.peak = ComputePeakBound(s.plant, s.scaled, out.lyapunov.inputs);
  out.simulated = Simulate(MakeSimulationRequest(s));
  {
    const double alpha =
        AnalyzeExactStability(s.plant, s.physical, s.compensation.w_c).spectral_abscissa;
    out.transient_factor = std::exp(std::min(alpha * 0.75 * s.simulation.t_final, 700.0));
  }
  if (worst_case && out.peak.l1.stable) {
    const int n = s.n();
    VectorXd wbar(2 * n);
    wbar << out.lyapunov.inputs.xd3, out.lyapunov.inputs.z3rate;
    VectorXd wc(n);
    for (int i = 0; i < n; ++i) wc[i] = WorstCasePeak(s.plant, s.physical, out.peak.l1, wbar, i);
    out.worst_case_e1 = wc;
  }
  const SimulationResult& r = out.simulated;
  out.sound = r.status == SimulationResult::Status::kOk;
  if (out.sound) {
    if (out.lyapunov.ultimate_zeta && *out.lyapunov.ultimate_zeta < r.tail_max_zeta_bar)
      out.sound = false;
    if (out.lyapunov.ultimate_e1 &&
        (out.lyapunov.ultimate_e1->array() < r.tail_max_abs_e1.array()).any())
      out.sound = false;
    if (out.peak.status != PeakBound::Status::kNotApplicable &&
        (out.peak.peak_e1.array() < r.tail_max_abs_e1.array()).any())
      out.sound = false;
  }
  return out;
}

namespace {
double BoundAt(const Scenario& base, double omega, double kappa, TuneObjective obj) {
  Scenario s = base;
  s.scaled.omega = omega;
  s.scaled.kappa = kappa;
  s.physical = ToPhysical(s.scaled);
  CertificateSearcher searcher(s.plant, s.scaled);
  if (!searcher.Exists(omega)) return std::numeric_limits<double>::infinity();
  const BoundInputs in = DeriveBoundInputs(s);
  if (obj == TuneObjective::kTight) {
    const PeakBound pb = ComputePeakBound(s.plant, s.scaled, in);
    return pb.status == PeakBound::Status::kNotApplicable ? std::numeric_limits<double>::infinity()
                                                          : pb.peak_e1.maxCoeff();
  }
  const CertifiedBounds cb = ComputeCertifiedBounds(s, /*tune_for_bound=*/false);
  return cb.ultimate_e1 ? cb.ultimate_e1->maxCoeff() : std::numeric_limits<double>::infinity();
}
}  // namespace

TuneResult Tune(const Scenario& s, TuneObjective obj) {
  TuneResult out;
  if (s.compensation.w_c != DisturbanceCompensation::kObserver || !s.plant.model_matches()) {
    out.note = "the certificate theory needs w_c = z3 and B_model = B";
    return out;
  }
  const double w0 = s.scaled.omega;
  const double start = BoundAt(s, w0, s.scaled.kappa, obj);
  out.start_bound = std::isfinite(start) ? start : 0.0;
  // The searched box in (log ω, log κ): ω ∈ [w0/30, 30 w0], κ ∈ [1e-2, 3]; a 7×4 grid first.
  const std::vector<double> lb{std::log(w0 / 30.0), std::log(1e-2)};
  const std::vector<double> ub{std::log(w0 * 30.0), std::log(3.0)};
  double best = std::isfinite(start) ? start : std::numeric_limits<double>::infinity();
  double bz = std::log(w0), bk = std::log(s.scaled.kappa);
  for (int i = 0; i <= 6; ++i)
    for (int k = 0; k <= 3; ++k) {
      const double zw = lb[0] + (ub[0] - lb[0]) * i / 6.0;
      const double zk = lb[1] + (ub[1] - lb[1]) * k / 3.0;
      const double v = BoundAt(s, std::exp(zw), std::exp(zk), obj);
      ++out.evaluations;
      if (v < best) {
        best = v;
        bz = zw;
        bk = zk;
      }
    }
  if (!std::isfinite(best)) {
    out.note = "no certified (omega, kappa) in the searched box";
    return out;
  }
  struct Data {
    const Scenario* s;
    TuneObjective obj;
    int* evals;
  } data{&s, obj, &out.evaluations};
  nlopt::opt o(nlopt::LN_SBPLX, 2);
  o.set_lower_bounds(lb);
  o.set_upper_bounds(ub);
  o.set_min_objective(
      [](unsigned, const double* z, double*, void* d) {
        Data& D = *static_cast<Data*>(d);
        ++*D.evals;
        const double v = BoundAt(*D.s, std::exp(z[0]), std::exp(z[1]), D.obj);
        return std::isfinite(v) ? v : 1e300;
      },
      &data);
  o.set_maxeval(obj == TuneObjective::kTight ? 60 : 40);
  o.set_xtol_rel(1e-4);
  o.set_initial_step(std::vector<double>{0.5, 0.5});
  // Clamped: a grid point computed in floating point can sit an ulp outside the box.
  std::vector<double> z{std::clamp(bz, lb[0], ub[0]), std::clamp(bk, lb[1], ub[1])};
  double v = best;
  out.note = internal::RunNlopt(o, z, v, "NLopt Subplex");
  if (v < best) {
    best = v;
    bz = z[0];
    bk = z[1];
  }
  out.found = true;
  out.omega = std::exp(bz);
  out.kappa = std::exp(bk);
  out.bound = best;
  return out;
}

}  // namespace adrcert
