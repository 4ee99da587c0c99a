#include "adrcert/simulation.h"

#include <Eigen/LU>
#include <algorithm>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <unsupported/Eigen/MatrixFunctions>

#include "adrcert/scaling.h"
#include "adrcert/spectral.h"
#include "check.h"

namespace adrcert {

namespace odeint = boost::numeric::odeint;
using State = std::vector<double>;

namespace {

// Thrown by the observers to stop the integration at divergence.
struct Diverged {
  double t;
  std::string why;
};

// The loop's constant data in flat arrays (no allocation on the hot path).
struct Loop {
  int n = 0;
  std::vector<double> B, B0, B0inv;  // row-major n×n
  std::vector<double> Kp, Kd, K1, K2, K3, Tinv;
  double c = 1.0;  // w_c on/off
  const LoopModel* model = nullptr;
  const Trajectory* traj = nullptr;
  Eigen::VectorXd S;  // ζ̄ = S ζ (MATH.md §4)
  // Work arrays.
  mutable std::vector<double> d0, d1, d2, d3, hu, tmp, hp, qv, v, r;

  void MatVec(const std::vector<double>& M, const double* x, double* y) const {
    for (int i = 0; i < n; ++i) {
      double s = 0.0;
      for (int j = 0; j < n; ++j) s += M[i * n + j] * x[j];
      y[i] = s;
    }
  }
  void Reference(double t) const {
    traj->Evaluate(t, {d0.data(), d1.data(), d2.data(), d3.data()});
  }
  // h_u = h1(ẑ1, ẑ2) + h2(xd, xd') (eq:general:known dynamics compensation); needs Reference.
  void Compensation(const double* z1, const double* z2) const {
    for (int i = 0; i < n; ++i) hu[i] = 0.0;
    if (model->h1) {
      model->h1.value(z1, z2, tmp.data());
      for (int i = 0; i < n; ++i) hu[i] += tmp[i];
    }
    if (model->h2) {
      model->h2.value(d0.data(), d1.data(), tmp.data());
      for (int i = 0; i < n; ++i) hu[i] += tmp[i];
    }
  }
  // v = B0⁻¹(Kp(xd − ẑ1) + Kd(xd' − ẑ2) − h_u + xd'' − c ẑ3) (eq:general:control law).
  void Law(const double* z1, const double* z2, const double* z3, double* out) const {
    for (int i = 0; i < n; ++i)
      r[i] = Kp[i] * (d0[i] - z1[i]) + Kd[i] * (d1[i] - z2[i]) - hu[i] + d2[i] - c * z3[i];
    MatVec(B0inv, r.data(), out);
  }
  // Plant's h and q at (x1, x2, u, t) into hp, qv.
  void Disturbances(const double* x1, const double* x2, const double* u, double t) const {
    if (model->h)
      model->h.value(x1, x2, hp.data());
    else
      std::fill(hp.begin(), hp.end(), 0.0);
    if (model->q)
      model->q.value(x1, x2, u, t, qv.data());
    else
      std::fill(qv.begin(), qv.end(), 0.0);
  }
};

Loop MakeLoop(const SimulationRequest& req) {
  Loop L;
  const int n = L.n = req.plant.n();
  auto flat = [n](const Eigen::MatrixXd& M) {
    std::vector<double> v(n * n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) v[i * n + j] = M(i, j);
    return v;
  };
  L.B = flat(req.plant.B);
  L.B0 = flat(req.plant.B_model);
  L.B0inv = flat(req.plant.B_model.inverse());
  const PhysicalGains g = ToPhysical(req.gains);
  auto vec = [](const Eigen::VectorXd& x) {
    return std::vector<double>(x.data(), x.data() + x.size());
  };
  L.Kp = vec(g.Kp);
  L.Kd = vec(g.Kd);
  L.K1 = vec(g.K1);
  L.K2 = vec(g.K2);
  L.K3 = vec(g.K3);
  L.Tinv = vec(req.plant.T.cwiseInverse());
  L.c = req.w_c == DisturbanceCompensation::kObserver ? 1.0 : 0.0;
  L.model = &req.model;
  L.traj = &req.trajectory;
  L.S = ErrorScalingDiagonal(n, req.gains.omega, req.gains.kappa);
  for (auto* w : {&L.d0, &L.d1, &L.d2, &L.d3, &L.hu, &L.tmp, &L.hp, &L.qv, &L.v, &L.r})
    w->assign(n, 0.0);
  return L;
}

// Metrics accumulated at evaluation points.
struct Metrics {
  Eigen::VectorXd max_e1, tail_e1;
  double tail_zeta = 0.0;
  double tail_start = 0.0;
  double threshold = 1e8;
  std::vector<double> zeta;  // 6n work
  void Init(int n, double t_final, double thr) {
    max_e1 = tail_e1 = Eigen::VectorXd::Zero(n);
    tail_start = 0.75 * t_final;
    threshold = thr;
    zeta.assign(6 * n, 0.0);
  }
};

// Divergence test on the bandwidth-normalized state [x1, x2/ω, ‖B‖u/ω², ẑ1, ẑ2/ω, ẑ3/ω²]
// (entries with the units of x1, like ζ̄), so that the large but finite transients of
// high-gain observers (ẑ3 ~ K3 e) are not mistaken for divergence. `scale` holds the six
// block factors; entries past 6n (integrals) are only checked for finiteness.
void CheckFinite(const double* s, std::size_t count, int n, const double scale[6], double thr,
                 double t) {
  for (std::size_t j = 0; j < count; ++j) {
    if (!std::isfinite(s[j])) throw Diverged{t, "a state entry became non-finite"};
    const std::size_t block = j / n;
    if (block < 6 && std::abs(s[j]) * scale[block] > thr)
      throw Diverged{t, "the normalized state exceeded the divergence threshold"};
  }
}

// At one evaluation point (state x1..z3 and the applied v): e1, ζ̄ and the recorded row.
// Needs L.Reference(t) and L.Compensation done, and L.hp, L.qv at the point.
void Evaluate(const Loop& L, const double* x1, const double* x2, const double* u, const double* z1,
              const double* z2, const double* z3, const double* v, double t, Metrics& m,
              SimulationResult* rec) {
  const int n = L.n;
  for (int i = 0; i < n; ++i) {
    const double e1 = L.d0[i] - x1[i];
    m.max_e1[i] = std::max(m.max_e1[i], std::abs(e1));
    if (t >= m.tail_start) m.tail_e1[i] = std::max(m.tail_e1[i], std::abs(e1));
  }
  if (t >= m.tail_start) {
    double s2 = 0.0;
    for (int i = 0; i < n; ++i) {
      const double z3true = L.qv[i] + L.hp[i] - L.hu[i];  // z3 = q + h − h_u
      const double zeta[6] = {L.d0[i] - x1[i], L.d1[i] - x2[i], x1[i] - z1[i],
                              x2[i] - z2[i],   z3true - z3[i],  v[i] - u[i]};
      for (int k = 0; k < 6; ++k) {
        const double zb = L.S[k * n + i] * zeta[k];
        s2 += zb * zb;
      }
    }
    m.tail_zeta = std::max(m.tail_zeta, std::sqrt(s2));
  }
  if (rec) {
    rec->times.push_back(t);
    std::vector<double> row;
    row.reserve(10 * n);
    for (int i = 0; i < n; ++i) {
      const double vals[10] = {L.d0[i], x1[i], x2[i],           u[i],           v[i], z1[i],
                               z2[i],   z3[i], L.d0[i] - x1[i], L.d1[i] - x2[i]};
      row.insert(row.end(), vals, vals + 10);
    }
    rec->rows.push_back(std::move(row));
  }
}

// ∫ f over a uniform grid with spacing dt: composite Simpson on an even number of
// intervals, the last interval by the 3-point end correction when the count is odd.
double Simpson(const std::vector<double>& f, double dt) {
  const std::size_t m = f.size();
  if (m < 2) return 0.0;
  if (m == 2) return 0.5 * dt * (f[0] + f[1]);
  const std::size_t intervals = m - 1;
  const std::size_t even = intervals % 2 == 0 ? intervals : intervals - 1;
  double sum = 0.0;
  for (std::size_t k = 0; k + 2 <= even; k += 2) sum += f[k] + 4.0 * f[k + 1] + f[k + 2];
  sum *= dt / 3.0;
  if (even != intervals)  // last interval: ∫ over [m−2, m−1] of the parabola through the last 3
    sum += dt * (-f[m - 3] + 8.0 * f[m - 2] + 5.0 * f[m - 1]) / 12.0;
  return sum;
}

std::vector<std::string> Columns(int n) {
  static const char* names[10] = {"xd", "x1", "x2", "u", "v", "z1", "z2", "z3", "e1", "e2"};
  std::vector<std::string> c;
  for (int i = 0; i < n; ++i)
    for (const char* nm : names) c.push_back(std::string(nm) + "[" + std::to_string(i) + "]");
  return c;
}

State InitialState(const SimulationRequest& req, int blocks) {
  const int n = req.plant.n();
  const SimulationSettings& s = req.settings;
  State x(blocks * n, 0.0);
  const Eigen::VectorXd* init[6] = {&s.x1, &s.x2, &s.u, &s.z1, &s.z2, &s.z3};
  for (int b = 0; b < 6 && b < blocks; ++b)
    for (int i = 0; i < n && i < init[b]->size(); ++i) x[b * n + i] = (*init[b])[i];
  return x;
}

// ---- continuous mode --------------------------------------------------------------------
struct ContinuousSystem {
  const Loop* L;
  // s = [x1 x2 u z1 z2 z3] (6n).
  void operator()(const State& s, State& ds, double t) const {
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

// Per-axis discrete observer ẑ⁺ = Φ ẑ + Γy y + Γw w, w = B0 v + h_u.
struct DiscreteObserver {
  Eigen::Matrix3d Phi;
  Eigen::Vector3d Gy, Gw;
};

DiscreteObserver Discretize(double k1, double k2, double k3, double h,
                            SimulationSettings::Discretization d) {
  Eigen::Matrix3d Ao;
  Ao << -k1, 1, 0, -k2, 0, 1, -k3, 0, 0;
  const Eigen::Vector3d Ly(k1, k2, k3), Ew(0, 1, 0);
  DiscreteObserver o;
  if (d == SimulationSettings::Discretization::kForwardEuler) {
    o.Phi = Eigen::Matrix3d::Identity() + h * Ao;
    o.Gy = h * Ly;
    o.Gw = h * Ew;
  } else {
    // Exact zero-order hold: exp([Ao Ly Ew; 0 0 0]·h) (Van Loan's block form).
    Eigen::Matrix<double, 5, 5> M = Eigen::Matrix<double, 5, 5>::Zero();
    M.block<3, 3>(0, 0) = Ao;
    M.col(3).head<3>() = Ly;
    M.col(4).head<3>() = Ew;
    const Eigen::Matrix<double, 5, 5> E = (M * h).exp();
    o.Phi = E.block<3, 3>(0, 0);
    o.Gy = E.col(3).head<3>();
    o.Gw = E.col(4).head<3>();
  }
  return o;
}

}  // namespace

std::string ValidateSimulationSettings(const SimulationSettings& s, int n) {
  using internal::Num;
  if (!(s.t_final > 0.0) || !std::isfinite(s.t_final))
    return "simulation.t_final = " + Num(s.t_final) + ": expected a positive duration [s]";
  if (!(s.rtol > 0.0 && s.rtol <= 0.1))
    return "simulation.rtol = " + Num(s.rtol) + ": expected a tolerance in (0, 0.1]";
  if (!(s.atol > 0.0))
    return "simulation.atol = " + Num(s.atol) + ": expected a positive tolerance";
  if (!(s.sample_rate > 0.0) || !std::isfinite(s.sample_rate))
    return "simulation.sample_rate = " + Num(s.sample_rate) + ": expected a positive rate [Hz]";
  if (s.mode == SimulationSettings::Mode::kSampled && s.t_final * s.sample_rate > 1e9)
    return "simulation.sample_rate = " + Num(s.sample_rate) +
           ": expected at most 1e9 samples over t_final";
  if (!(s.output_rate > 0.0) || !std::isfinite(s.output_rate))
    return "simulation.output_rate = " + Num(s.output_rate) + ": expected a positive rate [Hz]";
  if (s.t_final * s.output_rate > 1e7)
    return "simulation.output_rate = " + Num(s.output_rate) + ": expected at most 1e7 output rows";
  if (s.encoder_bits < 0 || s.encoder_bits > 62)
    return "simulation.encoder_bits = " + std::to_string(s.encoder_bits) +
           ": expected 0 (off) or 1..62";
  if (!(s.noise_std >= 0.0))
    return "simulation.noise_std = " + Num(s.noise_std) + ": expected a number >= 0";
  if (s.substeps < 1 || s.substeps > 1000)
    return "simulation.substeps = " + std::to_string(s.substeps) +
           ": expected an integer in [1, 1000]";
  if (!(s.divergence_threshold > 0.0))
    return "simulation.divergence_threshold = " + Num(s.divergence_threshold) +
           ": expected a positive number";
  const Eigen::VectorXd* init[6] = {&s.x1, &s.x2, &s.u, &s.z1, &s.z2, &s.z3};
  const char* names[6] = {"x1", "x2", "u", "z1", "z2", "z3"};
  for (int b = 0; b < 6; ++b)
    if (init[b]->size() != 0 && init[b]->size() != n)
      return std::string("simulation.initial.") + names[b] + ": expected " + std::to_string(n) +
             " entries";
  return {};
}

SimulationRequest MakeSimulationRequest(const Scenario& s) {
  SimulationRequest r;
  r.plant = s.plant;
  r.gains = s.scaled;
  r.w_c = s.compensation.w_c;
  r.model = MakeLoopModel(s);
  r.trajectory = s.trajectory;
  r.settings = s.simulation;
  return r;
}

SimulationResult Simulate(const SimulationRequest& req) {
  const int n = req.plant.n();
  ValidatePlant(req.plant);
  ValidateGains(req.gains, n, "gains");
  ValidateTrajectory(req.trajectory, n);
  if (const std::string e = ValidateSimulationSettings(req.settings, n); !e.empty())
    throw std::invalid_argument(e);
  const SimulationSettings& set = req.settings;
  const Loop L = MakeLoop(req);
  SimulationResult res;
  res.columns = Columns(n);
  SimulationResult* rec = req.record ? &res : nullptr;
  Metrics m;
  // Threshold relative to the problem's own size: reference, initial state, and 1.
  const double size =
      std::max({1.0, req.trajectory.Bounds()[0], set.x1.size() ? set.x1.cwiseAbs().maxCoeff() : 0.0,
                set.z1.size() ? set.z1.cwiseAbs().maxCoeff() : 0.0});
  m.Init(n, set.t_final, set.divergence_threshold * size);
  const double w = req.gains.omega;
  const double bnorm = req.plant.B.norm();
  const double block_scale[6] = {1.0, 1.0 / w, bnorm / (w * w), 1.0, 1.0 / w, 1.0 / (w * w)};
  const double dt_out = 1.0 / set.output_rate;

  try {
    if (set.mode == SimulationSettings::Mode::kContinuous) {
      // Evaluation grid: ≥ 2e4 points, and 20 per fastest time scale (observer 1/(3ω), lag T,
      // reference frequency), with the output times on it.
      double fastest = std::max(req.gains.omega * 3.0, req.plant.T.cwiseInverse().maxCoeff());
      for (const AxisTrajectory& a : req.trajectory.axes()) fastest = std::max(fastest, a.omega);
      double dt = std::min(set.t_final / 2e4, 0.05 / fastest);
      dt = std::max(dt, set.t_final / 2e6);
      const int per_out = std::max(1, static_cast<int>(std::ceil(dt_out / dt)));
      dt = dt_out / per_out;
      State x = InitialState(req, 6);
      ContinuousSystem sys{&L};
      long long k = 0;
      // ISE and ISC by Simpson's rule on the evaluation grid (not as ODE states, whose
      // absolute tolerance would swamp integrals of small errors).
      std::vector<std::vector<double>> e1sq(n), vsq(n);
      auto observe = [&](const State& s, double t) {
        CheckFinite(s.data(), s.size(), n, block_scale, m.threshold, t);
        const double *x1 = &s[0], *x2 = &s[n], *u = &s[2 * n], *z1 = &s[3 * n], *z2 = &s[4 * n],
                     *z3 = &s[5 * n];
        L.Reference(t);
        L.Compensation(z1, z2);
        L.Law(z1, z2, z3, L.v.data());
        L.Disturbances(x1, x2, u, t);
        Evaluate(L, x1, x2, u, z1, z2, z3, L.v.data(), t, m,
                 rec && k % per_out == 0 ? rec : nullptr);
        for (int i = 0; i < n; ++i) {
          const double e1 = L.d0[i] - x1[i];
          e1sq[i].push_back(e1 * e1);
          vsq[i].push_back(L.v[i] * L.v[i]);
        }
        ++k;
        res.t_end = t;
      };
      std::size_t steps = 0;
      if (req.integrator == ContinuousIntegrator::kDopri5) {
        auto stepper =
            odeint::make_dense_output(set.atol, set.rtol, odeint::runge_kutta_dopri5<State>());
        steps = odeint::integrate_const(stepper, sys, x, 0.0, set.t_final, dt, observe);
      } else {
        auto stepper =
            odeint::make_controlled(set.atol, set.rtol, odeint::runge_kutta_fehlberg78<State>());
        steps = odeint::integrate_const(stepper, sys, x, 0.0, set.t_final, dt, observe);
      }
      res.steps = static_cast<int>(std::min<std::size_t>(steps, std::numeric_limits<int>::max()));
      res.ISE.resize(n);
      res.ISC.resize(n);
      for (int i = 0; i < n; ++i) {
        res.ISE[i] = Simpson(e1sq[i], dt);
        res.ISC[i] = Simpson(vsq[i], dt);
      }
    } else {
      const double h = 1.0 / set.sample_rate;
      const long long samples = static_cast<long long>(std::llround(set.t_final * set.sample_rate));
      std::vector<DiscreteObserver> obs;
      for (int i = 0; i < n; ++i)
        obs.push_back(Discretize(L.K1[i], L.K2[i], L.K3[i], h, set.observer));
      const State init = InitialState(req, 6);
      State p(4 * n, 0.0);  // x1 x2 u ise
      std::copy(init.begin(), init.begin() + 3 * n, p.begin());
      std::vector<double> z(init.begin() + 3 * n, init.end());  // ẑ1 ẑ2 ẑ3
      std::vector<double> v(n, 0.0), v_prev(n, 0.0), w(n), y(n), isc(n, 0.0);
      const double quantum =
          set.encoder_bits > 0 ? 2.0 * M_PI / std::ldexp(1.0, set.encoder_bits) : 0.0;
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
      res.steps = static_cast<int>(std::min<long long>(samples, std::numeric_limits<int>::max()));
      res.ISE = Eigen::Map<const Eigen::VectorXd>(&p[3 * n], n);
      res.ISC = Eigen::Map<const Eigen::VectorXd>(isc.data(), n);
    }
  } catch (const Diverged& d) {
    res.status = SimulationResult::Status::kDiverged;
    res.t_end = d.t;
    res.message = d.why;
    return res;
  } catch (const std::exception& e) {  // Odeint giving up (e.g. step size underflow)
    res.status = SimulationResult::Status::kDiverged;
    res.message = std::string("the integrator stopped: ") + e.what();
    return res;
  }
  // Continuous mode: with h, h_u, q bounded (the scenario's models are), an exactly
  // unstable linear part (MATH.md §3) makes the state grow like exp(αt) whatever the run
  // length; such a run is reported as diverged even if it has not yet reached the threshold.
  if (set.mode == SimulationSettings::Mode::kContinuous) {
    const double alpha =
        SpectralAbscissa(InterconnectionMatrix(req.plant, ToPhysical(req.gains), req.w_c));
    if (alpha > 0.0) {
      res.status = SimulationResult::Status::kDiverged;
      res.message = "the linear loop is unstable (spectral abscissa " + internal::Num(alpha) +
                    " 1/s); the state grows like exp(alpha t)";
      return res;
    }
  }
  res.max_abs_e1 = m.max_e1;
  res.tail_max_abs_e1 = m.tail_e1;
  res.tail_max_zeta_bar = m.tail_zeta;
  if (!res.ISE.allFinite() || !res.ISC.allFinite()) {
    res.status = SimulationResult::Status::kDiverged;
    res.message = "an integral became non-finite";
  }
  return res;
}

}  // namespace adrcert
