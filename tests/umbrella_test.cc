// The umbrella header compiles on its own and exposes every layer.
#include <adrcert/adrcert.h>
#include <gtest/gtest.h>

#include <string>

namespace adrcert {
namespace {

TEST(Umbrella, VersionAndOneCallPerLayer) {
  EXPECT_EQ(std::string(kVersion), std::to_string(ADRCERT_VERSION_MAJOR) + "." +
                                       std::to_string(ADRCERT_VERSION_MINOR) + "." +
                                       std::to_string(ADRCERT_VERSION_PATCH));
  const Scenario s = DefaultScenario();                               // model
  EXPECT_EQ(s.physical().K1[0], 3.0);                                 // K1 = K̄1 ω, ω = 1
  EXPECT_GT(SpectralAbscissa(Eigen::MatrixXd::Identity(2, 2)), 0.0);  // numerics
  EXPECT_TRUE(AnalyzeExactStability(s.plant, s.physical(), s.compensation.w_c).stable());
  EXPECT_FALSE(ParseScenario(R"({"plant": {"B": 1, "T": 0.1},
                                  "gains": {"omega": 1, "kappa": 0.01}})")
                   .source.empty());                          // io
  EXPECT_EQ(ToString(OptimizedCertificate::Status::kCertified), "certified");  // analysis
}

}  // namespace
}  // namespace adrcert

namespace adrcert {
namespace {

// Every status enum's report names (the JSON "status" values of docs/json.md and the
// reports), value by value: ToString is indexed by declaration order.
TEST(Umbrella, StatusNames) {
  using SR = SimulationResult::Status;
  EXPECT_EQ(ToString(SR::kOk), "ok");
  EXPECT_EQ(ToString(SR::kDiverged), "diverged");
  EXPECT_EQ(ToString(SR::kIntegratorFailed), "integrator_failed");
  using PC = PaperCertificate::Status;
  EXPECT_EQ(ToString(PC::kCertified), "certified");
  EXPECT_EQ(ToString(PC::kNotPositiveDefinite), "not_positive_definite");
  EXPECT_EQ(ToString(PC::kVerificationFailed), "verification_failed");
  EXPECT_EQ(ToString(PC::kNotApplicable), "not_applicable");
  using OC = OptimizedCertificate::Status;
  EXPECT_EQ(ToString(OC::kCertified), "certified");
  EXPECT_EQ(ToString(OC::kNotFound), "not_found");
  EXPECT_EQ(ToString(OC::kVerificationFailed), "verification_failed");
  EXPECT_EQ(ToString(OC::kNotApplicable), "not_applicable");
  using TL = TimeConstantLimit::Status;
  EXPECT_EQ(ToString(TL::kFound), "found");
  EXPECT_EQ(ToString(TL::kStableThroughout), "stable_throughout_range");
  EXPECT_EQ(ToString(TL::kScenarioUnstable), "scenario_T_unstable");
  EXPECT_EQ(ToString(TL::kUndecided), "undecided");
  EXPECT_EQ(ToString(HurwitzVerdict::Decision::kUndecided), "undecided");
  EXPECT_EQ(ToString(PeakBound::Status::kExact), "exact");
  EXPECT_EQ(ToString(PeakBound::Status::kSmallGain), "small_gain");
  EXPECT_EQ(ToString(PeakBound::Status::kNotApplicable), "not_applicable");
  EXPECT_EQ(ToString(PeakBound::Status::kValueBounded), "value_bounded");
  EXPECT_EQ(ToString(EllipsoidBound::Status::kVerified), "verified");
  EXPECT_EQ(ToString(EllipsoidBound::Status::kNotFound), "not_found");
  EXPECT_EQ(ToString(EllipsoidBound::Status::kUnverified), "unverified");
  EXPECT_EQ(ToString(EllipsoidBound::Status::kNotApplicable), "not_applicable");
  EXPECT_EQ(ToString(Verdict::kProved), "proved");
  EXPECT_EQ(ToString(Verdict::kRefuted), "refuted");
  EXPECT_EQ(ToString(Verdict::kUndecided), "undecided");
  EXPECT_EQ(ToString(Verdict::kNotApplicable), "not_applicable");
  EXPECT_EQ(ToString(Termination::kComplete), "complete");
  EXPECT_EQ(ToString(Termination::kTimeLimit), "time_limit");
  EXPECT_EQ(ToString(Termination::kIterationLimit), "iteration_limit");
  EXPECT_EQ(ToString(Termination::kSolverFailure), "solver_failure");
  EXPECT_EQ(ToString(EdgeStatus::kFound), "found");
  EXPECT_EQ(ToString(EdgeStatus::kEmpty), "empty");
  EXPECT_EQ(ToString(EdgeStatus::kUndecided), "undecided");
  EXPECT_EQ(ToString(EdgeStatus::kNotApplicable), "not_applicable");
  EXPECT_EQ(ToString(CertificateVerification::Status::kBlocksNotPositiveDefinite),
            "blocks_not_positive_definite");
  EXPECT_EQ(ToString(HuDesign::kEstimate), "estimate");
  EXPECT_EQ(ToString(DisturbanceCompensation::kOff), "off");
  EXPECT_EQ(std::string(ToString(GainsForm::kPhysical)), "physical");
  EXPECT_EQ(ToString(TuneObjective::kLyapunov), "lyapunov");
  EXPECT_EQ(ToString(static_cast<PeakBound::Status>(9)), "unknown");
}

}  // namespace
}  // namespace adrcert
