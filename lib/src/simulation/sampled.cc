// The sampled-data runner of the simulator (simulation.h): the loop as firmware runs it.
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <limits>
#include <random>
#include <unsupported/Eigen/MatrixFunctions>

#include "adrcert/analysis/sampled_loop.h"
#include "loop.h"

namespace adrcert::internal {

namespace odeint = boost::numeric::odeint;

namespace {
// ---- sampled mode -------------------------------------------------------------------------
struct PlantSystem {
  const Loop* L;
  const double* v;  // held input
  // p = [x1 x2 u ise] (4n).
  void operator()(const State& p, State& dp, double t) const {
    const Loop& l = *L;
    const int n = l.n;
    const double *x1 = &p[0], *x2 = &p[n], *u = &p[2 * n];
    l.Disturbances(x1, x2, u, t);
    l.MatVec(l.B, u, &dp[n]);
    for (int i = 0; i < n; ++i) {
      dp[i] = x2[i];
      dp[n + i] += l.hp[i] + l.qv[i];
      dp[2 * n + i] = l.Tinv[i] * (v[i] - u[i]);
    }
    // xd only for the ISE integrand: position of each axis.
    l.traj->Position(t, l.d0.data());
    for (int i = 0; i < n; ++i) {
      const double e1 = l.d0[i] - x1[i];
      dp[3 * n + i] = e1 * e1;
    }
  }
};

}  // namespace

void RunSampled(const RunContext& c, SimulationResult& res) {
  const auto& [req, L, m, rec, block_scale, dt_out, deadline] = c;
  const SimulationSettings& set = req.settings;
  const int n = L.n;
  const double h = 1.0 / set.sample_rate;
  const long long samples = static_cast<long long>(std::llround(set.t_final * set.sample_rate));
  std::vector<DiscreteObserver> obs;  // the analysis's discretization (sampled_loop.h)
  for (int i = 0; i < n; ++i)
    obs.push_back(DiscretizeObserver(L.K1[i], L.K2[i], L.K3[i], h, set.observer));
  const State init = InitialState(req, 6);
  State p(4 * n, 0.0);  // x1 x2 u ise
  std::copy(init.begin(), init.begin() + 3 * n, p.begin());
  std::vector<double> z(init.begin() + 3 * n, init.end());  // ẑ1 ẑ2 ẑ3
  std::vector<double> v(n, 0.0), v_prev(n, 0.0), w(n), y(n), isc(n, 0.0);
  const double quantum = set.encoder_step();
  std::mt19937 rng(set.seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  odeint::runge_kutta4<State> rk;
  PlantSystem plant{&L, v.data()};
  double next_out = 0.0;
  const double hs = h / set.substeps;
  for (long long k = 0; k <= samples; ++k) {
    const double t = k * h;
    CheckFinite(p.data(), 3 * n, n, block_scale, m.threshold, t);
    CheckFinite(z.data(), z.size(), n, block_scale + 3, m.threshold, t);
    CheckFinite(p.data() + 3 * n, n, n, block_scale, 1e300, t);
    double *z1 = &z[0], *z2 = &z[n], *z3 = &z[2 * n];
    // Measurement: encoder quantization, then noise.
    for (int i = 0; i < n; ++i) {
      double yi = p[i];
      if (quantum > 0.0) yi = quantum * std::round(yi / quantum);
      if (set.noise_std > 0.0) yi += set.noise_std * noise(rng);
      y[i] = yi;
    }
    L.Reference(t);
    L.Compensation(z1, z2);
    std::vector<double>& v_new = L.v;
    L.Law(z1, z2, z3, v_new.data());
    for (int i = 0; i < n; ++i) {
      v[i] = set.delay ? v_prev[i] : v_new[i];
      v_prev[i] = v_new[i];
    }
    L.Disturbances(&p[0], &p[n], &p[2 * n], t);
    const bool record = rec && t >= next_out - 1e-9 * h;
    if (record) next_out += dt_out;
    Evaluate(L, &p[0], &p[n], &p[2 * n], z1, z2, z3, v.data(), t, m, record ? rec : nullptr);
    res.t_end = t;
    if (k == samples) break;
    if (DeadlinePassed(c, k, t)) {
      res.status = SimulationResult::Status::kTimeLimit;
      break;
    }
    // Observer update with the applied v (eq:general:observer, discretized).
    L.MatVec(L.B0, v.data(), w.data());
    for (int i = 0; i < n; ++i) w[i] += L.hu[i];
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d zi(z1[i], z2[i], z3[i]);
      const Eigen::Vector3d zn = obs[i].Phi * zi + obs[i].Gy * y[i] + obs[i].Gw * w[i];
      z1[i] = zn[0];
      z2[i] = zn[1];
      z3[i] = zn[2];
    }
    // Plant between samples with the held v.
    double tt = t;
    for (int s = 0; s < set.substeps; ++s, tt += hs) rk.do_step(plant, p, tt, hs);
    for (int i = 0; i < n; ++i) isc[i] += v[i] * v[i] * h;
  }
  const long long done = std::llround(res.t_end * set.sample_rate);  // samples taken
  res.steps = static_cast<int>(std::min<long long>(done, std::numeric_limits<int>::max()));
  res.ISE = Eigen::Map<const Eigen::VectorXd>(&p[3 * n], n);
  res.ISC = Eigen::Map<const Eigen::VectorXd>(isc.data(), n);
}

}  // namespace adrcert::internal
