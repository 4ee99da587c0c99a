#include "adrcert/analysis/numerical_warnings.h"

#include <cmath>

#include "common/check.h"

namespace adrcert {

std::vector<std::string> NumericalWarnings(const Plant& plant, const ScaledGains& g) {
  using internal::Num;
  std::vector<std::string> out;
  for (int i = 0; i < g.n(); ++i) {
    std::string axis = "[";  // built in steps: GCC 12 warns falsely on "[" + to_string(i)
    axis += std::to_string(i);
    axis += ']';
    const double ko = g.k1[i] * g.k2[i];
    const double mo = (ko - g.k3[i]) / ko;
    if (mo < kHurwitzMarginWarning)
      out.push_back("gains.observer" + axis + ": Hurwitz margin (K1*K2 - K3)/(K1*K2) = " + Num(mo) +
                    " below " + Num(kHurwitzMarginWarning) +
                    ": observer poles within about that of the imaginary axis; exact verdicts "
                    "near them may be undecided");
    const double zc = g.kd[i] / (2.0 * std::sqrt(g.kp[i]));
    if (zc < kHurwitzMarginWarning)
      out.push_back("gains.controller" + axis + ": damping Kd/(2 sqrt(Kp)) = " + Num(zc) +
                    " below " + Num(kHurwitzMarginWarning) +
                    ": controller poles near the imaginary axis; exact verdicts near them may "
                    "be undecided");
  }
  const std::pair<const char*, const Eigen::MatrixXd*> mats[] = {{"plant.B", &plant.B},
                                                                 {"plant.B_model", &plant.B_model}};
  for (const auto& [name, M] : mats) {
    const double c = ConditionNumber(*M);
    if (c > kConditionWarning)
      out.push_back(std::string(name) + ": condition number " + Num(c) + " above " +
                    Num(kConditionWarning) +
                    ": the loop carries its inverse, so exact verdicts may be undecided and "
                    "certificates fail to verify");
    if (M == &plant.B && plant.model_matches()) break;  // B_model = B: one message
  }
  return out;
}

}  // namespace adrcert
