// The sampled-data runner of the simulator (simulation.h): the loop as firmware runs it.
#include <array>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <unsupported/Eigen/MatrixFunctions>

#include "adrcert/analysis/sampled_loop.h"
#include "loop.h"

namespace adrcert::internal {

namespace odeint = boost::numeric::odeint;

namespace {
// ---- sampled mode -------------------------------------------------------------------------
// xd at the RK4 stage times of one sample interval [t0, t0 + h] (the ISE integrand). The
// stage times are t0 + k·hs/2, k = 0 … 2·substeps. Where every axis is a sine or a constant,
// xd(t0 + δ) = xd(t0)·cos(ωδ) + (xd'(t0)/ω)·sin(ωδ) from the sample's own reference values and
// a table of cos, sin(ω·k·hs/2): no trigonometric call on the stage times (the numbers
// differ from sin(ω(t0 + δ)) by rounding only; every sample restarts from the exact
// xd(t0)). Otherwise the last position is kept: stages 2 and 3 share a time.
class StagePositions {
 public:
  StagePositions(const Loop& L, double hs, int substeps) : L_(L), half_(0.5 * hs) {
    const int n = L.n;
    rotation_ = true;
    for (const AxisTrajectory& a : L.traj->axes())
      rotation_ = rotation_ && (a.type == AxisTrajectory::Type::kConstant ||
                                (a.type == AxisTrajectory::Type::kSine && a.omega > 0.0));
    if (!rotation_) return;
    const int stages = 2 * substeps + 1;
    cos_.assign(static_cast<std::size_t>(stages * n), 1.0);
    sin_.assign(static_cast<std::size_t>(stages * n), 0.0);
    inv_omega_.assign(static_cast<std::size_t>(n), 0.0);
    for (int i = 0; i < n; ++i) {
      const AxisTrajectory& a = L.traj->axes()[static_cast<std::size_t>(i)];
      if (a.type != AxisTrajectory::Type::kSine) continue;
      inv_omega_[static_cast<std::size_t>(i)] = 1.0 / a.omega;
      for (int k = 0; k < stages; ++k) {
        cos_[static_cast<std::size_t>(k * n + i)] = std::cos(a.omega * k * half_);
        sin_[static_cast<std::size_t>(k * n + i)] = std::sin(a.omega * k * half_);
      }
    }
    x0_.assign(static_cast<std::size_t>(n), 0.0);
    w0_.assign(static_cast<std::size_t>(n), 0.0);
    out_.assign(static_cast<std::size_t>(n), 0.0);
  }
  // After L.Reference(t0): d0 = xd(t0), d1 = xd'(t0).
  void Start(double t0) {
    t0_ = t0;
    cached_t_ = t0;  // d0 holds xd(t0), the same numbers as Position(t0)
    if (!rotation_) return;
    for (int i = 0; i < L_.n; ++i) {
      x0_[static_cast<std::size_t>(i)] = L_.d0[static_cast<std::size_t>(i)];
      w0_[static_cast<std::size_t>(i)] =
          L_.d1[static_cast<std::size_t>(i)] * inv_omega_[static_cast<std::size_t>(i)];
    }
  }
  const double* At(double t) {
    if (!rotation_) {
      if (!(t == cached_t_)) {
        L_.traj->Position(t, L_.d0.data());
        cached_t_ = t;
      }
      return L_.d0.data();
    }
    const long k = std::lround((t - t0_) / half_);
    const int n = L_.n;
    for (int i = 0; i < n; ++i) {
      const std::size_t j = static_cast<std::size_t>(k * n + i);
      out_[static_cast<std::size_t>(i)] =
          x0_[static_cast<std::size_t>(i)] * cos_[j] + w0_[static_cast<std::size_t>(i)] * sin_[j];
    }
    return out_.data();
  }

 private:
  const Loop& L_;
  double half_;
  bool rotation_ = false;
  double t0_ = 0.0, cached_t_ = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> cos_, sin_, inv_omega_, x0_, w0_, out_;
};

// The plant between samples: p = [x1 x2 u ise] (4n), in a std::array for one axis (the
// common case: no allocation) and a std::vector otherwise; odeint's RK4 does the same
// arithmetic on both. odeint copies the system: the stage positions live with the caller.
template <class S>
struct PlantSystem {
  const Loop* L;
  const double* v;  // held input
  StagePositions* xd;
  void operator()(const S& p, S& dp, double t) const {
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
    const double* d = xd->At(t);
    for (int i = 0; i < n; ++i) {
      const double e1 = d[i] - x1[i];
      dp[3 * n + i] = e1 * e1;
    }
  }
};

}  // namespace

namespace {

template <class S>
void RunSampledWith(const RunContext& c, SimulationResult& res) {
  const auto& [req, L, m, rec, block_scale, dt_out, deadline] = c;
  const SimulationSettings& set = req.settings;
  const int n = L.n;
  const double h = 1.0 / set.sample_rate;
  const long long samples = static_cast<long long>(std::llround(set.t_final * set.sample_rate));
  std::vector<DiscreteObserver> obs;  // the analysis's discretization (sampled_loop.h)
  for (int i = 0; i < n; ++i)
    obs.push_back(DiscretizeObserver(L.K1[i], L.K2[i], L.K3[i], h, set.observer));
  const State init = InitialState(req, 6);
  S p{};  // x1 x2 u ise
  if constexpr (std::is_same_v<S, State>) p.assign(4 * n, 0.0);
  std::copy(init.begin(), init.begin() + 3 * n, p.begin());
  std::vector<double> z(init.begin() + 3 * n, init.end());  // ẑ1 ẑ2 ẑ3
  std::vector<double> v(n, 0.0), v_prev(n, 0.0), w(n), y(n), isc(n, 0.0);
  const double quantum = set.encoder_step();
  std::mt19937 rng(set.seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  odeint::runge_kutta4<S> rk;
  const double hs = h / set.substeps;
  StagePositions positions(L, hs, set.substeps);
  // With a plant schedule the plant's B and lags follow it (a copy of the loop; the observer,
  // the law and the metrics keep the request's).
  Loop switched = L;
  Eigen::MatrixXd Bk;
  Eigen::VectorXd Tk;
  PlantSystem<S> plant{req.plant_at_sample ? &switched : &L, v.data(), &positions};
  double next_out = 0.0;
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
    positions.Start(t);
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
    if (req.plant_at_sample) {
      Bk = req.plant.B;
      Tk = req.plant.T;
      req.plant_at_sample(k, Bk, Tk);
      if (Bk.rows() != n || Bk.cols() != n || !Bk.allFinite())
        throw std::invalid_argument("plant_at_sample: B at sample " + std::to_string(k) +
                                    ": expected a finite " + std::to_string(n) + "x" +
                                    std::to_string(n) + " matrix");
      if (Tk.size() != n || !Tk.allFinite() || !(Tk.array() > 0.0).all())
        throw std::invalid_argument("plant_at_sample: T at sample " + std::to_string(k) +
                                    ": expected " + std::to_string(n) + " finite lags > 0 [s]");
      for (int r = 0; r < n; ++r) {
        switched.Tinv[static_cast<std::size_t>(r)] = 1.0 / Tk[r];
        for (int q = 0; q < n; ++q) switched.B[static_cast<std::size_t>(r * n + q)] = Bk(r, q);
      }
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

}  // namespace

void RunSampled(const RunContext& c, SimulationResult& res) {
  if (c.L.n == 1)
    RunSampledWith<std::array<double, 4>>(c, res);
  else
    RunSampledWith<State>(c, res);
}

}  // namespace adrcert::internal
