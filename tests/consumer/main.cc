// Downstream use of the installed library: the paper plant's exact ω_max at κ = 0.01.
#include <adrcert/adrcert.h>

#include <cmath>
#include <cstdio>

int main() {
  const adrcert::Plant plant =
      adrcert::MakePlant(Eigen::MatrixXd::Ones(1, 1), Eigen::VectorXd::Constant(1, 0.1));
  const adrcert::IntervalSet set = adrcert::StableOmegaIntervals(
      plant, adrcert::BandwidthGains(1, 1.0, 0.01), adrcert::DisturbanceCompensation::kObserver,
      adrcert::LogScanOptions{});
  const auto sup = set.sup();
  // Routh–Hurwitz reference 336.128452535848 (see exact_stability_test.cc).
  if (!sup || std::abs(*sup / 336.128452535848 - 1.0) > 1e-8) {
    std::fprintf(stderr, "unexpected omega_max\n");
    return 1;
  }
  return 0;
}
