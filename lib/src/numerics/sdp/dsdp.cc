#include "dsdp.h"

#include <string>

#if ADRCERT_HAVE_DSDP

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

extern "C" {
#include <dsdp5.h>
}

namespace adrcert::internal {

bool DsdpAvailable() { return true; }

namespace {

const char* ReasonText(DSDPTerminationReason r) {
  switch (r) {
    case DSDP_CONVERGED:
      return "converged";
    case DSDP_INFEASIBLE_START:
      return "infeasible start";
    case DSDP_SMALL_STEPS:
      return "small steps";
    case DSDP_INDEFINITE_SCHUR_MATRIX:
      return "indefinite Schur matrix";
    case DSDP_MAX_IT:
      return "iteration limit";
    case DSDP_NUMERICAL_ERROR:
      return "numerical error";
    case DSDP_UPPERBOUND:
      return "objective bound reached";
    case DSDP_USER_TERMINATION:
      return "user termination";
    case CONTINUE_ITERATING:
      break;
  }
  return "not finished";
}

struct DsdpHandle {
  DSDP dsdp = nullptr;
  ~DsdpHandle() {
    if (dsdp) DSDPDestroy(dsdp);
  }
};

// Lower triangle of a symmetric matrix in DSDP's packed index i(i+1)/2 + j (i ≥ j), scaled.
void Packed(const Eigen::MatrixXd& M, double scale, std::vector<int>& ind,
            std::vector<double>& val) {
  ind.clear();
  val.clear();
  for (int i = 0; i < M.rows(); ++i)
    for (int j = 0; j <= i; ++j) {
      const double x = 0.5 * (M(i, j) + M(j, i));
      if (x != 0.0) {
        ind.push_back(i * (i + 1) / 2 + j);
        val.push_back(scale * x);
      }
    }
}

}  // namespace

SdpSummary DsdpSdpSolver::Solve(const SdpProblem& p, const Eigen::VectorXd& /*y0*/,
                                const SdpOptions& options) {
  SdpSummary out;
  out.termination = SdpTermination::kSolverFailure;
  const double gap_tolerance = options.relative_gap;
  const int max_iterations = options.max_iterations;
  const int m = static_cast<int>(p.c.size());
  const int nblocks = static_cast<int>(p.blocks.size());
  DsdpHandle h;
  if (DSDPCreate(m, &h.dsdp) != 0) {
    out.message = "DSDPCreate failed";
    return out;
  }
  SDPCone cone = nullptr;
  if (DSDPCreateSDPCone(h.dsdp, nblocks, &cone) != 0) {
    out.message = "DSDPCreateSDPCone failed";
    return out;
  }
  // DSDP keeps pointers to the data: it lives in `store` until DSDPDestroy.
  std::vector<std::vector<int>> store_i;
  std::vector<std::vector<double>> store_v;
  store_i.reserve(static_cast<std::size_t>(nblocks) * static_cast<std::size_t>(m + 1));
  store_v.reserve(store_i.capacity());
  int info = 0;
  for (int b = 0; b < nblocks && info == 0; ++b) {
    const AffineLmiBlock& blk = p.blocks[static_cast<std::size_t>(b)];
    const int size = static_cast<int>(blk.F0.rows());
    info |= SDPConeSetBlockSize(cone, b, size);
    for (int k = -1; k < m && info == 0; ++k) {
      const Eigen::MatrixXd& F = k < 0 ? blk.F0 : blk.Fk[static_cast<std::size_t>(k)];
      store_i.emplace_back();
      store_v.emplace_back();
      Packed(F, k < 0 ? 1.0 : -1.0, store_i.back(), store_v.back());
      if (store_i.back().empty()) continue;
      info |= SDPConeSetASparseVecMat(cone, b, k + 1, size, 1.0, 0, store_i.back().data(),
                                             store_v.back().data(),
                                             static_cast<int>(store_i.back().size()));
    }
  }
  for (int k = 0; k < m && info == 0; ++k)
    info |= DSDPSetDualObjective(h.dsdp, k + 1, -p.c[k]);  // DSDP maximizes: b = −c
  if (info == 0) info |= DSDPSetGapTolerance(h.dsdp, gap_tolerance);
  if (info == 0) info |= DSDPSetMaxIts(h.dsdp, max_iterations);
  if (info == 0) info |= DSDPSetup(h.dsdp);
  if (info != 0) {
    out.message = "DSDP set-up failed";
    return out;
  }
  info = DSDPSolve(h.dsdp);
  DSDPTerminationReason reason = CONTINUE_ITERATING;
  DSDPStopReason(h.dsdp, &reason);
  DSDPSolutionType type = DSDP_PDUNKNOWN;
  DSDPGetSolutionType(h.dsdp, &type);
  DSDPGetIts(h.dsdp, &out.iterations);
  out.message = ReasonText(reason);
  Eigen::VectorXd y(m);
  if (DSDPGetY(h.dsdp, y.data(), m) == 0 && y.allFinite()) {
    out.y = y;
    out.objective = p.c.dot(y);
  }
  const bool converged =
      info == 0 && reason == DSDP_CONVERGED && type == DSDP_PDFEASIBLE && out.y.size() == m;
  out.feasible = converged;
  if (converged) {
    out.termination = SdpTermination::kConverged;
    out.gap_bound = gap_tolerance * std::max(1.0, std::abs(out.objective));
  } else if (reason == DSDP_MAX_IT) {
    out.termination = SdpTermination::kIterationLimit;
  } else if (reason == DSDP_INFEASIBLE_START || type == DSDP_INFEASIBLE) {
    out.termination = SdpTermination::kInfeasible;
  }
  return out;
}

}  // namespace adrcert::internal

#else  // built without DSDP (lib/CMakeLists.txt: not found, or ADRCERT_WITH_DSDP off)

namespace adrcert::internal {

bool DsdpAvailable() { return false; }

SdpSummary DsdpSdpSolver::Solve(const SdpProblem&, const Eigen::VectorXd&, const SdpOptions&) {
  SdpSummary out;
  out.termination = SdpTermination::kNotAvailable;
  out.message = "DSDP is not built in (configure found no libdsdp-dev)";
  return out;
}

}  // namespace adrcert::internal

#endif
