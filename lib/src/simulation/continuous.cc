// The continuous-time runner of the simulator (simulation.h).
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <limits>

#include "loop.h"

namespace adrcert::internal {

namespace odeint = boost::numeric::odeint;

namespace {
// ---- continuous mode --------------------------------------------------------------------
struct ContinuousSystem {
  const Loop* L;
  const RunContext* ctx;
  long long* evaluations;  // the budget is also checked here: a stiff loop can take
                           // millions of steps between two grid points
  // s = [x1 x2 u z1 z2 z3] (6n).
  void operator()(const State& s, State& ds, double t) const {
    if (DeadlinePassed(*ctx, (*evaluations)++, t)) throw TimeLimitReached{t};
    const Loop& l = *L;
    const int n = l.n;
    const double *x1 = &s[0], *x2 = &s[n], *u = &s[2 * n], *z1 = &s[3 * n], *z2 = &s[4 * n],
                 *z3 = &s[5 * n];
    l.Reference(t);
    l.Compensation(z1, z2);
    l.Law(z1, z2, z3, l.v.data());
    l.Disturbances(x1, x2, u, t);
    l.MatVec(l.B, u, &ds[n]);
    l.MatVec(l.B0, l.v.data(), l.tmp.data());
    for (int i = 0; i < n; ++i) {
      ds[i] = x2[i];                                // x1' = x2
      ds[n + i] += l.hp[i] + l.qv[i];               // x2' = B u + h + q
      ds[2 * n + i] = l.Tinv[i] * (l.v[i] - u[i]);  // u' = T⁻¹(v − u)
      const double innov = x1[i] - z1[i];           // (eq:general:observer)
      ds[3 * n + i] = l.K1[i] * innov + z2[i];
      ds[4 * n + i] = l.K2[i] * innov + z3[i] + l.hu[i] + l.tmp[i];
      ds[5 * n + i] = l.K3[i] * innov;
    }
  }
};

}  // namespace

void RunContinuous(const RunContext& c, SimulationResult& res) {
  const auto& [req, L, m, rec, block_scale, dt_out, deadline] = c;
  const SimulationSettings& set = req.settings;
  const int n = L.n;
  const ContinuousGrid grid = MakeContinuousGrid(req);
  const double dt = grid.dt;
  const long long per_out = grid.per_out;
  State x = InitialState(req, 6);
  long long k = 0, evaluations = 1;
  ContinuousSystem sys{&L, &c, &evaluations};
  // ISE and ISC by Simpson's rule on the evaluation grid (not as ODE states, whose
  // absolute tolerance would swamp integrals of small errors).
  std::vector<SimpsonSum> ise(n), isc(n);
  auto observe = [&](const State& s, double t) {
    CheckFinite(s.data(), s.size(), n, block_scale, m.threshold, t);
    const double *x1 = &s[0], *x2 = &s[n], *u = &s[2 * n], *z1 = &s[3 * n], *z2 = &s[4 * n],
                 *z3 = &s[5 * n];
    L.Reference(t);
    L.Compensation(z1, z2);
    L.Law(z1, z2, z3, L.v.data());
    L.Disturbances(x1, x2, u, t);
    Evaluate(L, x1, x2, u, z1, z2, z3, L.v.data(), t, m, rec && k % per_out == 0 ? rec : nullptr);
    for (int i = 0; i < n; ++i) {
      const double e1 = L.d0[i] - x1[i];
      ise[i].Add(e1 * e1);
      isc[i].Add(L.v[i] * L.v[i]);
    }
    res.t_end = t;
    if (DeadlinePassed(c, k++, t)) throw TimeLimitReached{t};
  };
  std::size_t steps = 0;
  try {
    if (req.integrator == ContinuousIntegrator::kDopri5) {
      auto stepper =
          odeint::make_dense_output(set.atol, set.rtol, odeint::runge_kutta_dopri5<State>());
      steps = odeint::integrate_const(stepper, sys, x, 0.0, set.t_final, dt, observe);
    } else {
      auto stepper =
          odeint::make_controlled(set.atol, set.rtol, odeint::runge_kutta_fehlberg78<State>());
      steps = odeint::integrate_const(stepper, sys, x, 0.0, set.t_final, dt, observe);
    }
  } catch (const TimeLimitReached&) {  // metrics over the grid points reached
    res.status = SimulationResult::Status::kTimeLimit;
    steps = 0;  // odeint does not report its count when stopped
  }
  res.steps = static_cast<int>(std::min<std::size_t>(steps, std::numeric_limits<int>::max()));
  res.ISE.resize(n);
  res.ISC.resize(n);
  for (int i = 0; i < n; ++i) {
    res.ISE[i] = ise[i].Value(dt);
    res.ISC[i] = isc[i].Value(dt);
  }
}

}  // namespace adrcert::internal
