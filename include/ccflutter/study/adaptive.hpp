#pragma once
// Adaptive studies (docs/CONFIG.md "search" and "refine"): the cases are not all known before the
// run; each round's cases follow from the outcomes of the earlier rounds.
//
//   search: the value of one config parameter at which an outcome (a numeric column of the
//           outcome tables, io/outcome_table.hpp) reaches a target, for every combination of the
//           swept parameters: a coarse scan brackets every crossing of the target, then Brent's
//           safeguarded root finder closes in on each.
//   refine: in a sweep, wherever neighbouring values of one swept parameter differ in which
//           events exist (a mode's flutter or divergence onset or recovery appears or vanishes),
//           bisection locates the change to a tolerance.
//
// Each combination of the other swept parameters is a *task*, solved on its own. Every
// evaluation is an ordinary case (validated, keyed, cached, computed by the runner's
// compute_case), stored in the result file with the other cases. A shard (--shard I/N) solves the
// tasks t with t mod N = I; case indices are fixed by the task, not by the order of completion:
//   search: index = task * max_evaluations + k (k-th evaluation of the task);
//   refine: the sweep's own cases keep their indices 0 .. n-1; refinements of task t get
//           n + t * max_evaluations + k,
// so `merge` of the shards gives the file of the unsharded run. The results go to the design
// tables "tasks" and "search" or "refine" (io::ResultFile::design_tables, /study/outcomes/).

#include <atomic>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ccflutter/study/config.hpp"
#include "ccflutter/study/runner.hpp"
#include "ccflutter/study/study.hpp"
#include "ccflutter/study/value.hpp"

namespace ccflutter::study {

struct SearchSpec {
  std::string parameter;           ///< dotted config key with a numeric value; not swept
  double low = 0, high = 0;        ///< `range: [low, high]`, low < high
  int scan = 9;                    ///< coarse scan points, both ends included (>= 2)
  bool log_scale = false;          ///< `scale: log`: scan points evenly spaced in log (low > 0)
  std::string outcome;             ///< numeric column of the modes (mode given) or cases table
  std::string mode;                ///< mode label; "" for an outcome of the cases table
  double target = 0;
  double tolerance = 1e-4;         ///< relative: the critical value is bracketed to tolerance*|x|
  double absolute_tolerance = 0;   ///< in the parameter's units; the larger of the two applies
  int max_evaluations = 40;        ///< per task, scan included
  /// A missing value of an onset outcome (no onset below the last airspeed) counts as +infinity.
  bool missing_is_above = false;
};

struct RefineSpec {
  std::string parameter;           ///< a swept key whose values are all numbers
  double tolerance = 1e-3;         ///< relative to the swept range (max - min) of the parameter
  double absolute_tolerance = 0;   ///< in the parameter's units; the larger of the two applies
  int max_evaluations = 40;        ///< per task, refinements only
};

struct AdaptiveSpec {
  std::optional<SearchSpec> search;
  std::optional<RefineSpec> refine;
};

/// The `search:` and `refine:` blocks of a study file (null if it has neither), checked against
/// the expanded `study`; problems go to `d` located at the key.
std::shared_ptr<const AdaptiveSpec> read_adaptive_spec(const Value& study_file, const Study& study,
                                                       Diagnostics& d);

/// The first round's cases of this shard (the scan of every task, or the sweep's own cases), for
/// --dry-run: later rounds depend on the outcomes.
std::vector<PlannedCase> plan_adaptive(const LoadedStudy& study, const RunOptions& options,
                                       InputCache& cache);

/// Run a search or refine study round by round (cases computed on `options.threads` threads,
/// through the cache), and write the result file with every evaluated case and the design
/// tables. `stop` ends it after the cases in progress: the file is written with complete = false.
/// Throws InputError if an evaluation's config is invalid (before it computes anything of that
/// round), IoError if files cannot be written.
RunReport run_adaptive(const LoadedStudy& study, const RunOptions& options, InputCache& cache,
                       const std::atomic<bool>& stop, const RunObserver& observer);

// ---- building blocks (public for tests) -------------------------------------------------------

/// Brent's method (R. P. Brent, Algorithms for Minimization without Derivatives, 1973, ch. 4;
/// the zbrent form of Numerical Recipes) in reverse communication: the caller evaluates f at
/// next() and passes the value to tell(). Inverse quadratic interpolation or secant steps,
/// safeguarded by bisection, keep a bracket [b, c] with f(b), f(c) of opposite signs; a
/// non-finite value (a missing onset counted as +infinity) forces bisection.
class BrentSolver {
 public:
  /// f(a) and f(b) of opposite signs (or one zero); `tolerance(x)`: the full bracket width to reach.
  BrentSolver(double a, double fa, double b, double fb, double relative_tolerance,
              double absolute_tolerance);
  bool converged() const { return converged_; }
  /// The point to evaluate next (only while !converged()).
  double next() const { return b_; }
  void tell(double fx);
  /// The best estimate (the end of the bracket with the smaller |f|) and the bracket.
  double root() const { return b_; }
  double f_root() const { return fb_; }
  double other_end() const { return c_; }
  double f_other_end() const { return fc_; }
  int evaluations() const { return evaluations_; }

 private:
  void advance();  // run until the next evaluation is needed or the bracket is closed
  double a_, b_, c_, fa_, fb_, fc_, d_ = 0, e_ = 0;
  double relative_, absolute_;
  bool converged_ = false;
  int evaluations_ = 0;
};

}  // namespace ccflutter::study
