#pragma once
/// @file outcome.h
/// The one vocabulary in which the library states what it decided (docs/json.md,
/// "Verdicts"): a Verdict about a claim, how the computation behind it ended, the argument
/// that decided it and a message. The detailed status enums of each analysis (their JSON
/// `status` strings) say *why*; an Outcome says *what is known*.

#include <string>
#include <string_view>


namespace adrcert {

/// What is known about a claim ("the loop is stable", "a certificate exists at ω", …).
enum class Verdict {
  kProved,         ///< the claim holds, by the argument in Outcome::decided_by.
  kRefuted,        ///< the claim is false, proved (e.g. a point proved unstable).
  kUndecided,      ///< neither could be proved (near a boundary, a budget ran out, …).
  kNotApplicable,  ///< the claim is outside the theory for this loop (e.g. w_c off).
};
/// "proved", "refuted", "undecided", "not_applicable".
std::string_view ToString(Verdict v);

/// How the computation behind a verdict ended.
enum class Termination {
  kComplete,        ///< it ran to its end.
  kTimeLimit,       ///< RunControl's budget or cancel stopped it (the result is partial).
  kIterationLimit,  ///< a solver's iteration or evaluation budget stopped it.
  kSolverFailure,   ///< a numerical solver failed (never blamed on the input).
};
/// "complete", "time_limit", "iteration_limit", "solver_failure".
std::string_view ToString(Termination t);

/// A verdict with its termination, the argument that decided it and a message.
struct Outcome {
  Verdict verdict = Verdict::kUndecided;
  Termination termination = Termination::kComplete;
  /// The argument behind a proved or refuted verdict, as the JSON's `decided_by` names it
  /// ("lyapunov_inertia", "branch_and_bound", "robust_certificate", …); empty otherwise.
  std::string decided_by;
  std::string message;  ///< what a reader should know about it; may be empty.

  [[nodiscard]] bool proved() const { return verdict == Verdict::kProved; }
  [[nodiscard]] bool refuted() const { return verdict == Verdict::kRefuted; }
  [[nodiscard]] bool decided() const { return proved() || refuted(); }
};

}  // namespace adrcert
