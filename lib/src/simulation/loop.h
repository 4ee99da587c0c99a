#pragma once
// Internal: the simulator's shared core — the loop's constant data in flat arrays, the
// control law and observer terms of docs/theory.md §1, the metrics accumulated at evaluation
// points, divergence detection, and the two runners (continuous.cc, sampled.cc).
// Not installed.

#include <Eigen/Core>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "adrcert/model/scaling.h"
#include "adrcert/simulation/simulation.h"

namespace adrcert::internal {

using State = std::vector<double>;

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
  Eigen::VectorXd S;  // ζ̄ = S ζ (docs/theory.md §4)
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
  // Plant's h and q at (x1, x2, u, t) into hp, qv (an absent term stays the zeros MakeLoop
  // wrote: nothing else writes hp or qv).
  void Disturbances(const double* x1, const double* x2, const double* u, double t) const {
    if (model->h) model->h.value(x1, x2, hp.data());
    if (model->q) model->q.value(x1, x2, u, t, qv.data());
  }
};

inline Loop MakeLoop(const SimulationRequest& req) {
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

// Where output rows go: stored in a result, or handed to the request's sink.
struct Recorder {
  SimulationResult* res;  // null when streaming
  const std::function<void(double, const std::vector<double>&)>* sink;
  std::vector<double> row;  // work
  void Add(double t) {
    if (res) {
      res->times.push_back(t);
      res->rows.push_back(row);
    } else {
      (*sink)(t, row);
    }
  }
};

// Thrown by a runner's observer when the run's deadline has passed (caught by the runner,
// which then finishes its metrics over [0, t]).
struct TimeLimitReached {
  double t;
};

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
inline void CheckFinite(const double* s, std::size_t count, int n, const double scale[6],
                        double thr, double t) {
  for (std::size_t j = 0; j < count; ++j) {
    if (!std::isfinite(s[j])) throw Diverged{t, "a state entry became non-finite"};
    const std::size_t block = j / n;
    if (block < 6 && std::abs(s[j]) * scale[block] > thr)
      throw Diverged{t, "the normalized state exceeded the divergence threshold"};
  }
}

// At one evaluation point (state x1..z3 and the applied v): e1, ζ̄ and the recorded row.
// Needs L.Reference(t) and L.Compensation done, and L.hp, L.qv at the point.
inline void Evaluate(const Loop& L, const double* x1, const double* x2, const double* u,
                     const double* z1, const double* z2, const double* z3, const double* v,
                     double t, Metrics& m, Recorder* rec) {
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
    std::vector<double>& row = rec->row;
    row.clear();
    for (int i = 0; i < n; ++i) {
      const double vals[10] = {L.d0[i], x1[i], x2[i],           u[i],           v[i], z1[i],
                               z2[i],   z3[i], L.d0[i] - x1[i], L.d1[i] - x2[i]};
      row.insert(row.end(), vals, vals + 10);
    }
    rec->Add(t);
  }
}

// ∫ f over a uniform grid with spacing dt, accumulated point by point (no memory that grows
// with the run): composite Simpson on an even number of intervals, the last interval by the
// 3-point end correction when the count is odd.
class SimpsonSum {
 public:
  void Add(double f) {
    f_[0] = f_[1];
    f_[1] = f_[2];
    f_[2] = f;
    if (++m_ >= 3 && m_ % 2 == 1) pairs_ += f_[0] + 4.0 * f_[1] + f_[2];
  }
  [[nodiscard]] double Value(double dt) const {
    if (m_ < 2) return 0.0;
    if (m_ == 2) return 0.5 * dt * (f_[1] + f_[2]);
    double sum = pairs_ * dt / 3.0;
    if (m_ % 2 == 0)  // odd interval count: ∫ over the last interval of the parabola
      sum += dt * (-f_[0] + 8.0 * f_[1] + 5.0 * f_[2]) / 12.0;  // through the last 3 points
    return sum;
  }

 private:
  long long m_ = 0;           // points added
  double f_[3] = {0, 0, 0};   // the last three, newest last
  double pairs_ = 0.0;        // Σ f[k] + 4 f[k+1] + f[k+2] over the completed pairs
};

// The loop's fastest rate [1/s]: the observer (3ω), the lag (1/T), the reference frequency.
// It sets the continuous mode's evaluation grid.
inline double FastestRate(const SimulationRequest& req) {
  double fastest = std::max(3.0 * req.gains.omega, req.plant.T.cwiseInverse().maxCoeff());
  for (const AxisTrajectory& a : req.trajectory.axes()) fastest = std::max(fastest, a.omega);
  return fastest;
}

// The rate that bounds the adaptive integrator's step [1/s], and what it is: the fastest
// rate above, the disturbance's frequency, or the stiffness a steep friction model adds
// (its slope fc·ft, in the plant or in the compensation). It sets the work estimate.
struct StiffestRate {
  double rate = 0.0;
  const char* what = "";
};
inline StiffestRate Stiffest(const SimulationRequest& req) {
  StiffestRate s{3.0 * req.gains.omega, "the observer, 3 omega"};
  auto take = [&s](double rate, const char* what) {
    if (rate > s.rate) s = {rate, what};
  };
  take(req.plant.T.cwiseInverse().maxCoeff(), "the lag, 1/T");
  for (const AxisTrajectory& a : req.trajectory.axes()) take(a.omega, "the reference frequency");
  take(req.model.q.max_frequency, "the disturbance q's frequency");
  take(req.model.h.max_slope, "the friction slope fc*ft");
  take(req.model.h1.max_slope, "the compensation's slope fc*ft");
  return s;
}

// The continuous mode's evaluation grid: ≥ 2e4 points, and 20 per fastest time scale
// (observer 1/(3ω), lag T, reference frequency), with the output times on it — dt is then
// shortened to dt_out/k, and every per_out-th point is an output row. An output interval
// beyond 2e6 grid steps (longer than the run) leaves the grid alone and records t = 0 only
// (and never overflows the step count). The grid is the same whether rows are kept or not,
// so keeping rows never changes the metrics.
struct ContinuousGrid {
  double dt = 0.0;
  long long per_out = 0;
  [[nodiscard]] double points(double t_final) const { return t_final / dt + 1.0; }
};
inline ContinuousGrid MakeContinuousGrid(const SimulationRequest& req) {
  const SimulationSettings& set = req.settings;
  const double fastest = FastestRate(req);
  ContinuousGrid g;
  g.dt = std::max(std::min(set.t_final / 2e4, 0.05 / fastest), set.t_final / 2e6);
  g.per_out = std::numeric_limits<long long>::max();
  const double dt_out = 1.0 / set.output_rate;
  if (const double ratio = std::ceil(dt_out / g.dt); ratio <= 2e6) {
    g.per_out = std::max(1LL, static_cast<long long>(ratio));
    g.dt = dt_out / static_cast<double>(g.per_out);
  }
  return g;
}

inline State InitialState(const SimulationRequest& req, int blocks) {
  const int n = req.plant.n();
  const SimulationSettings& s = req.settings;
  State x(blocks * n, 0.0);
  const Eigen::VectorXd* init[6] = {&s.x1, &s.x2, &s.u, &s.z1, &s.z2, &s.z3};
  for (int b = 0; b < 6 && b < blocks; ++b)
    for (int i = 0; i < n && i < init[b]->size(); ++i) x[b * n + i] = (*init[b])[i];
  return x;
}

/// What both runners share: the loop, the metrics, the divergence scale and the output
/// interval.
struct RunContext {
  const SimulationRequest& req;
  const Loop& L;
  Metrics& m;
  Recorder* rec;  ///< where rows are recorded (null: not recorded).
  const double* block_scale;
  double dt_out;
  Deadline* deadline;  ///< checked every kDeadlineStride evaluation points or samples.
};

inline constexpr long long kDeadlineStride = 256;

// Every kDeadlineStride calls: progress, and true once the deadline has passed.
inline bool DeadlinePassed(const RunContext& c, long long k, double t) {
  if (k % kDeadlineStride != 0) return false;
  c.deadline->Report(t, c.req.settings.t_final);
  return c.deadline->Passed();
}

/// Continuous mode: controller and observer in continuous time, adaptive Odeint stepper.
/// Fills ISE, ISC, steps, t_end. @throws Diverged; Odeint's errors propagate.
void RunContinuous(const RunContext& c, SimulationResult& res);
/// Sampled mode: controller and observer at the sample rate, plant by RK4 in between.
void RunSampled(const RunContext& c, SimulationResult& res);

}  // namespace adrcert::internal
