#pragma once
/// @file robust_certificate.h
/// The certified robust set (docs/theory.md §11): one quadratic V = ξᵀPξ for every vertex of the
/// box, A(θ_i)ᵀP + PA(θ_i) + 2αP ≺ 0, in the coordinates of robust_loop.h. The loop matrix
/// is multi-affine in the parameters, so the vertex conditions hold on the whole box and
/// for parameters that vary in time arbitrarily inside it (gain s(t), lag T(t), friction and
/// compensation slopes: an LTV sector, circle-criterion type): V' ≤ −2αV and
/// ‖ξ(t)‖ ≤ √cond(P)·e^{−αt}‖ξ(0)‖.
///
/// When the lag range reaches T_lo = 0 the vertex set in T⁻¹ is a ray; P is then
/// ũ-decoupled, P = blkdiag(P5, D) with D diagonal positive, so that −T⁻¹ enters the
/// ũ block as −2T⁻¹D ≼ 0 and only the vertex T⁻¹ = 1/T_hi is needed (this is the paper's
/// T-monotone claim). Otherwise P is full and both τ vertices are used.
///
/// The SDP — at a fixed α, maximize t with −(A_iᵀP + PA_i) − 2αP ⪰ tI, P ⪰ tI, P ⪯ I —
/// is solved by DSDP (Debian libdsdp-dev; numerics/sdp/dsdp.h) in balanced, time-
/// normalized coordinates (D_b⁻¹A D_b/σ, D_b from balancing the centre of the box, σ its
/// spectral radius): existence at α = 0, then bisection on α (upper bound
/// −max_i α(A(θ_i)): no common V decays faster than its slowest vertex). The solver's answer is
/// never trusted: P is mapped back to ξ and certified only when P ≻ 0 and every vertex block
/// −(A_iᵀP + PA_i) − 2αP pass CheckPositiveDefinite with the stated margin.

#include <Eigen/Core>
#include <functional>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "adrcert/analysis/robust_loop.h"
#include "adrcert/model/gains.h"
#include "adrcert/numerics/interval_search.h"
#include "adrcert/numerics/positive_definite.h"

namespace adrcert {

struct RobustCertificateOptions {
  bool maximize_decay = true;  ///< false: existence only (the ω scans).
  /// The further row: V = ξᵀ(P0 + T⁻¹P1)ξ, affine in T⁻¹ (Gahinet, Apkarian & Chilali, IEEE
  /// TAC 41(3), 1996). Needs a time-invariant lag T ∈ [T_lo, T_hi] with 0 < T_lo < T_hi, and
  /// one axis per solve (n = 1 or decoupled axes); s and the slopes may still vary in time.
  /// P1 has no ũ coupling and P1(ũ,ũ) ≤ 0, which makes A(τ)ᵀP(τ) + P(τ)A(τ) convex in
  /// τ = T⁻¹ (its τ² term is −2P1(ũ,ũ)e_ũe_ũᵀ ⪰ 0), so the two τ vertices suffice.
  bool parameter_dependent = false;
  double decay_tolerance = 0.02;  ///< bisection on α stops at (hi − lo) ≤ tol·hi.
  /// The SDP solver: the project's barrier method (numerics/sdp/barrier.h, the default) or
  /// Debian's DSDP 5.8 (numerics/sdp/dsdp.h), kept as an independent cross-check.
  enum class Solver { kBarrier, kDsdp };
  Solver solver = Solver::kBarrier;
  int max_iterations = 300;  ///< Newton steps (barrier) or DSDP iterations per SDP solve.
  int max_vertices = 1024;   ///< larger boxes are reported undecided.
  double margin = kDefaultPositiveDefiniteMargin;  ///< CheckPositiveDefinite's δ.
  /// Polled before each SDP solve and, with the barrier, before each of its Newton steps
  /// (may be empty): once it returns true no further SDP is solved. A search that has verified a V
  /// keeps it (with maximize_decay, the best rate verified so far, a lower bound on the best); one
  /// that has not is undecided, with a note saying so. The ω sets count every point not yet tested
  /// as undecided (the workflow's budget, StageRunner).
  std::function<bool()> stop;
  /// Whether `stop` is set and returns true.
  [[nodiscard]] bool Stopped() const { return stop && stop(); }
  /// Empty when valid, else a message naming the field.
  [[nodiscard]] std::string Validate() const;
};

struct RobustVertex {
  int axis = -1;      ///< −1: the whole loop; ≥ 0: a vertex of that axis alone (decoupled).
  RobustPoint point;  ///< of length 1 when axis ≥ 0.
};

struct RobustCertificate {
  enum class Status {
    kCertified,      ///< P and every vertex block verified (Cholesky with margin).
    kNotFound,       ///< the solver proved the largest margin t* < 0 at α = 0 (barrier: by
                     ///< its central-path gap bound; DSDP: converged), i.e. no quadratic V
                     ///< with cond(P) ≤ 1e6 in its coordinates up to solver accuracy (and,
                     ///< on the boxes of RobustOneSdpApplies, the gains lie above the one-SDP
                     ///< edge); or a vertex is not Hurwitz.
    kUndecided,      ///< the solver stalled, the verification failed, or the box was too large.
    kNotApplicable,  ///< parameter_dependent asked where its assumptions fail (see note).
  };
  Status status = Status::kUndecided;
  [[nodiscard]] bool certified() const { return status == Status::kCertified; }
  double decay_rate = 0.0;         ///< verified α [1/s] (V' ≤ −2αV); 0 unless certified.
  double decay_upper_bound = 0.0;  ///< −max_i α(A(θ_i)) [1/s]: no common V does better;
                                   ///< NaN where a verified rate exceeds it (the vertices'
                                   ///< double-precision eigenvalues are then not accurate).
  Eigen::MatrixXd P;               ///< in ξ = [x1 x2 ẑ1 ẑ2 ẑ3 ũ], λ_max(P) = 1 (P0 when
                                   ///< parameter-dependent).
  Eigen::MatrixXd P1;  ///< parameter-dependent only: V = ξᵀ(P + P1/T)ξ [s⁻¹·P1].
  bool parameter_dependent = false;
  bool u_decoupled = false;     ///< P = blkdiag(P5, diagonal): valid for every T ≤ T_hi.
  bool axes_decoupled = false;  ///< solved per axis (B_ref, B_model diagonal).
  /// Solved per axis in the modal coordinates of ModalBox (coupled B_model = B_ref, alike
  /// gains, one s, no slope; robust_loop.h); P is carried back to ξ and verified there.
  bool modal_axes = false;
  /// modal_axes only: P is in the modal coordinates ξ̃ = Sξ (robust_loop.h), verified on the
  /// modal box, because carried back to ξ it failed the verification's margin.
  bool P_modal = false;
  std::vector<RobustVertex> vertices;
  /// Smallest Jacobi-scaled λ_min over P and the vertex blocks at decay_rate.
  double margin = 0.0;
  int iterations = 0;  ///< DSDP iterations, all solves.
  std::string note;    ///< how it ended (for reports).
};
/// "certified", "not_found", "undecided", "not_applicable".
std::string_view ToString(RobustCertificate::Status s);

/// Whether the parameter-dependent row applies to the box (one lag per solve: n = 1 or
/// decoupled axes; 0 < T_lo < T_hi on every axis); else `why` says what fails.
bool ParameterDependentApplies(const RobustBox& box, std::string* why = nullptr);

/// The common-V certificate at the given gains. The SDP bounds cond(P) by 1e6 in its own
/// coordinates; where it finds none on a box of RobustOneSdpApplies (and not
/// parameter-dependent), the gains are certified when they lie below the box's one-SDP edge
/// (RobustCertifiedEdge, with the edge's P carried to them and verified again).
/// @throws std::invalid_argument on an invalid box, gains or options.
RobustCertificate SearchRobustCertificate(const RobustBox& box, const PhysicalGains& gains,
                                          const RobustCertificateOptions& options = {});

/// The ω (fixed K̄, κ) with a verified common V (existence) inside `within` (the robust
/// exact set, a superset). Where RobustOneSdpApplies (and not parameter-dependent): the
/// interval (0, ω_c] of RobustCertifiedEdge clipped to `within`, its end moved up by the
/// capped existence test (steps 1e-6, 1e-5, … relative, then bisection to
/// max(scan.relative_tolerance, 1e-6)) where that test still certifies; where the
/// certificate needs cond(P) beyond the test's cap (e.g. w_c off) the end is the SDP's own
/// verified point, which the barrier leaves up to ~1e-4 short of the edge. Where every
/// T_lo = 0 and there is no slope but the axes are coupled (or the SDP is empty or
/// undecided), the set is still (0, ω_c) (the lag term is ⪰ 0 for any diagonal ũ block) and
/// ω_c is bisected with the existence test over `within` (where that test certifies the
/// first point of `within`: the capped SDP can miss certificates at small ω). Otherwise: a
/// scan at `scan`'s density. Ends to max(scan.relative_tolerance, 1e-6); undecided points count as
/// not certified (IntervalSet::undecided). `certified_already` (optional): ω inside one of its
/// intervals count as certified without a solve — for the parameter-dependent row, the common-V set
/// (a common V is the parameter-dependent V with P1 = 0, already verified).
IntervalSet RobustCertifiedOmegaIntervals(const RobustBox& box, const ScaledGains& gains,
                                          const IntervalSet& within, const LogScanOptions& scan,
                                          const RobustCertificateOptions& options = {},
                                          const IntervalSet* certified_already = nullptr);

/// The same set by the scan alone (the test oracle of the one-SDP path).
IntervalSet RobustCertifiedOmegaIntervalsByScan(const RobustBox& box, const ScaledGains& gains,
                                                const IntervalSet& within,
                                                const LogScanOptions& scan,
                                                const RobustCertificateOptions& options = {},
                                                const IntervalSet* certified_already = nullptr);

}  // namespace adrcert
