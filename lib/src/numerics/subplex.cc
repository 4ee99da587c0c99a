#include "numerics/subplex.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <nlopt.hpp>

namespace adrcert::internal {

namespace {

struct Objective {
  const std::function<double(std::span<const double>)>* f;
  const SubplexOptions* options;
  nlopt::opt* opt;
};

double Evaluate(unsigned n, const double* x, double* /*grad*/, void* data) {
  const Objective& o = *static_cast<const Objective*>(data);
  if (o.options->stop && o.options->stop()) o.opt->force_stop();
  return (*o.f)(std::span<const double>(x, n));
}

}  // namespace

std::string Subplex(const std::function<double(std::span<const double>)>& f, std::vector<double>& x,
                    double& value, const SubplexOptions& options) {
  nlopt::opt o(nlopt::LN_SBPLX, static_cast<unsigned>(x.size()));
  Objective data{&f, &options, &o};
  if (!options.lower.empty()) o.set_lower_bounds(options.lower);
  if (!options.upper.empty()) o.set_upper_bounds(options.upper);
  if (options.maximize)
    o.set_max_objective(Evaluate, &data);
  else
    o.set_min_objective(Evaluate, &data);
  if (options.max_evaluations > 0) o.set_maxeval(options.max_evaluations);
  if (options.xtol_rel > 0.0) o.set_xtol_rel(options.xtol_rel);
  if (options.xtol_abs > 0.0) o.set_xtol_abs(options.xtol_abs);
  if (!options.initial_step.empty()) o.set_initial_step(options.initial_step);
  if (std::isfinite(options.max_seconds)) o.set_maxtime(std::max(1e-3, options.max_seconds));
  const std::string label = "NLopt Subplex";
  try {
    const nlopt::result r = o.optimize(x, value);
    return label + (r == nlopt::MAXEVAL_REACHED   ? ": evaluation limit"
                    : r == nlopt::MAXTIME_REACHED ? ": time limit"
                                                  : ": converged");
  } catch (const std::exception& e) {
    return label + " stopped (" + e.what() + "); best point kept";
  }
}

}  // namespace adrcert::internal
