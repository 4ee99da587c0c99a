#include "dsdp_lmi.h"

#include <dlfcn.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

extern "C" {
#include <dsdp5.h>
}

// Defined by the linker in every dynamically linked program and shared object; absent (null,
// being weak) in a fully static one, the adrcert program of cmake/StaticCli.cmake.
extern "C" __attribute__((weak)) const char _DYNAMIC[];

namespace adrcert::internal {

namespace {

// DSDP is loaded on first use (dlopen), not linked: it is an optional solver, and with LAPACK,
// BLAS and gfortran behind it its loading cost every start of the CLI ~2.5 ms. The names come
// from the library CMake found (lib/CMakeLists.txt): its file name, then its full path.
#define ADRCERT_DSDP_FUNCTIONS(X)                                                               \
  X(DSDPCreate)                                                                                 \
  X(DSDPCreateSDPCone) X(DSDPDestroy) X(DSDPGetIts) X(DSDPGetSolutionType) X(DSDPGetY)          \
      X(DSDPSetDualObjective) X(DSDPSetGapTolerance) X(DSDPSetMaxIts) X(DSDPSetup) X(DSDPSolve) \
          X(DSDPStopReason) X(SDPConeSetASparseVecMat) X(SDPConeSetBlockSize)

struct DsdpApi {
#define ADRCERT_DSDP_DECLARE(f) decltype(&::f) f = nullptr;
  ADRCERT_DSDP_FUNCTIONS(ADRCERT_DSDP_DECLARE)
#undef ADRCERT_DSDP_DECLARE
  std::string error;  // empty: every function resolved
};

const DsdpApi& Dsdp() {
  static const DsdpApi api = [] {
    DsdpApi a;
    // Read through a volatile: GCC's -Waddress takes the weak array for never null.
    const char* volatile dynamic = _DYNAMIC;
    if (dynamic == nullptr) {
      // dlopen in a static program would bring a second C library into the process.
      a.error = "DSDP is not available in a statically linked program";
      return a;
    }
    void* lib = nullptr;
    for (const char* name : {ADRCERT_DSDP_SONAME, ADRCERT_DSDP_PATH})
      if ((lib = dlopen(name, RTLD_NOW | RTLD_LOCAL)) != nullptr) break;
    if (lib == nullptr) {
      const char* e = dlerror();
      a.error = std::string("DSDP could not be loaded (") + ADRCERT_DSDP_SONAME +
                "): " + (e ? e : "unknown error");
      return a;
    }
#define ADRCERT_DSDP_RESOLVE(f)                           \
  a.f = reinterpret_cast<decltype(&::f)>(dlsym(lib, #f)); \
  if (a.f == nullptr) {                                   \
    a.error = std::string("DSDP library lacks ") + #f;    \
    return a;                                             \
  }
    ADRCERT_DSDP_FUNCTIONS(ADRCERT_DSDP_RESOLVE)
#undef ADRCERT_DSDP_RESOLVE
    return a;
  }();
  return api;
}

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
    if (dsdp) Dsdp().DSDPDestroy(dsdp);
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

DsdpSolution MaximizeLmiDsdp(const LmiProblem& p, double gap_tolerance, int max_iterations) {
  DsdpSolution out;
  if (!Dsdp().error.empty()) {
    out.reason = Dsdp().error;
    return out;
  }
  const int m = static_cast<int>(p.c.size());
  const int nblocks = static_cast<int>(p.blocks.size());
  DsdpHandle h;
  if (Dsdp().DSDPCreate(m, &h.dsdp) != 0) {
    out.reason = "DSDPCreate failed";
    return out;
  }
  SDPCone cone = nullptr;
  if (Dsdp().DSDPCreateSDPCone(h.dsdp, nblocks, &cone) != 0) {
    out.reason = "DSDPCreateSDPCone failed";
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
    info |= Dsdp().SDPConeSetBlockSize(cone, b, size);
    for (int k = -1; k < m && info == 0; ++k) {
      const Eigen::MatrixXd& F = k < 0 ? blk.F0 : blk.Fk[static_cast<std::size_t>(k)];
      store_i.emplace_back();
      store_v.emplace_back();
      Packed(F, k < 0 ? 1.0 : -1.0, store_i.back(), store_v.back());
      if (store_i.back().empty()) continue;
      info |= Dsdp().SDPConeSetASparseVecMat(cone, b, k + 1, size, 1.0, 0, store_i.back().data(),
                                             store_v.back().data(),
                                             static_cast<int>(store_i.back().size()));
    }
  }
  for (int k = 0; k < m && info == 0; ++k)
    info |= Dsdp().DSDPSetDualObjective(h.dsdp, k + 1, p.c[k]);
  if (info == 0) info |= Dsdp().DSDPSetGapTolerance(h.dsdp, gap_tolerance);
  if (info == 0) info |= Dsdp().DSDPSetMaxIts(h.dsdp, max_iterations);
  if (info == 0) info |= Dsdp().DSDPSetup(h.dsdp);
  if (info != 0) {
    out.reason = "DSDP set-up failed";
    return out;
  }
  info = Dsdp().DSDPSolve(h.dsdp);
  DSDPTerminationReason reason = CONTINUE_ITERATING;
  Dsdp().DSDPStopReason(h.dsdp, &reason);
  DSDPSolutionType type = DSDP_PDUNKNOWN;
  Dsdp().DSDPGetSolutionType(h.dsdp, &type);
  Dsdp().DSDPGetIts(h.dsdp, &out.iterations);
  out.reason = ReasonText(reason);
  Eigen::VectorXd y(m);
  if (Dsdp().DSDPGetY(h.dsdp, y.data(), m) == 0 && y.allFinite()) {
    out.y = y;
    out.objective = p.c.dot(y);
  }
  out.converged =
      info == 0 && reason == DSDP_CONVERGED && type == DSDP_PDFEASIBLE && out.y.size() == m;
  return out;
}

}  // namespace adrcert::internal
