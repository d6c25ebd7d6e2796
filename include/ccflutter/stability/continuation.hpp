#pragma once
// Continuation of the tracked roots along a parameter t (airspeed, or the square root of the
// air density at the first airspeed) with its own step control, independent of the output grid.
//
// A step predicts every tracked root at t + h from the last two knots (cubic Hermite in t with
// the analytic slopes dp/dt = -y^H T_t z from left and right vectors), corrects it by Newton on
// the small rational form T(p; t) (roots.hpp) and accepts the step when every correction is
// small against the root's size and against its distance to every other known root (so no root
// can have jumped to another branch); else the step shrinks. Roots near the real axis are
// predicted in their pair coordinates (centre m, discriminant d: smooth through a split, where p
// has a square-root singularity), so that a complex pair splitting into two real roots, or two
// real roots joining, is stepped across and located. Where Newton cannot continue (a root joins
// an untracked one, a discontinuity), the step is taken by the eigen path: all roots of the state
// matrix, matched by ModeTracker, then polished by Newton. Every such step is counted.

#include <functional>
#include <memory>
#include <vector>

#include "ccflutter/stability/case_definition.hpp"
#include "ccflutter/stability/roots.hpp"
#include "ccflutter/stability/tracking.hpp"

namespace ccflutter::stability {

/// A one-parameter family of rational eigenproblems T(p; t).
class RootFamily {
 public:
  virtual ~RootFamily() = default;
  /// The form whose roots are tracked; throws Error where the aerodynamics is invalid.
  virtual RationalForm form(double t) const = 0;
  /// The same form with its derivative dT/dt (RationalForm::derivative), from which the
  /// continuation takes every slope dp/dt. The default is a central difference of the matrices
  /// of form(t -+ 1e-5 max(|t|, 1)) (synthetic families in tests); the model's families override
  /// it with the exact derivative.
  virtual RationalForm form_with_derivative(double t) const;
  /// Every root at t, vectors in the coordinates of form(t) (the eigen path).
  virtual RootSet roots(double t, const RationalForm& form) const = 0;
};

/// A family given by functions (synthetic families in tests).
class FunctionFamily : public RootFamily {
 public:
  using FormFunction = std::function<RationalForm(double)>;
  /// Roots by all_roots() of the form (the form must not be deflated).
  explicit FunctionFamily(FormFunction form) : form_(std::move(form)) {}
  RationalForm form(double t) const override { return form_(t); }
  RootSet roots(double t, const RationalForm& form) const override;

 private:
  FormFunction form_;
};

struct ContinuationOptions {
  double t_begin = 0.0, t_end = 1.0;
  double scale = 1.0;         ///< [rad/s] floor of root magnitudes in relative tests
  double accuracy = 1e-1;     ///< prediction error accepted per step, relative to |p| + scale
  double safety = 0.1;        ///< prediction error accepted per step, relative to the distance
                              ///< to the nearest other root (no branch jumps)
  double max_step = 0.125;    ///< [t] largest step
  double min_step = 1e-6;     ///< [t] below this the eigen path takes the step
  int max_knots = 20000;      ///< a continuation that needs more fails the case
  bool eigen_every_step = false;  ///< every step by the eigen path (the full solver)
  bool parity = false;        ///< record zero_crossing_sign at the knots (airspeed)
};

/// How the continuation went: the figures `run -v` and the benchmarks report.
struct ContinuationCounts {
  int knots = 0;           ///< accepted steps (knots after the first)
  int rejected = 0;        ///< steps retried smaller
  int eigen_steps = 0;     ///< steps taken by the eigen path
  int eigen_solves = 0;    ///< eigen solves of the state matrix (eigen steps, halvings, checks)
  int newton_solves = 0;   ///< Newton solves of one root
  int pair_solves = 0;     ///< pair solves near a split
  int evaluations = 0;     ///< roots wanted between knots (output points, event refinement)
  int transitions = 0;     ///< splits and joins of pairs located
  void add(const ContinuationCounts& o);
};

class Continuation {
 public:
  Continuation(const RootFamily& family, ContinuationOptions options, TrackingOptions tracking);

  /// The knots from `start` (at options.t_begin; its derivatives are computed here) to t_end.
  /// Throws NumericalError when the roots cannot be continued.
  std::vector<TrackState> run(TrackState start);

  /// Every tracked root (or only `mode` when >= 0; the others then stay at their prediction) at
  /// t in [a.t, b.t] of two adjacent knots, with slopes when `slopes`. Null when a root cannot
  /// be found there.
  std::optional<TrackState> evaluate(const TrackState& a, const TrackState& b, double t, int mode,
                                     bool slopes) const;

  /// Where mode `mode` changes between oscillatory and real inside [a.t, b.t] (a pair splits or
  /// joins), located to `tolerance`; the pair centre there in `center`. Null when not found.
  std::optional<double> transition(const TrackState& a, const TrackState& b, int mode,
                                   double tolerance, double* center) const;

  /// Solve the form at t for each tracked root from the prediction `predicted` (kinds, roots,
  /// vectors); slopes dp/dt from the form's derivative when `slopes` (the form must carry it).
  /// Null when a root is not found.
  std::optional<TrackState> correct(const TrackState& predicted, const RationalForm& form,
                                    bool slopes, int mode) const;

  /// Every root of the family's form at t matched to `predicted` by ModeTracker, then polished
  /// (the eigen path), with slopes from the form's derivative when it carries one.
  TrackState eigen_step(const TrackState& from, const TrackState* before, double t,
                        const RationalForm& form) const;

  /// The prediction at t from knot a (and knot b, when the same kinds: Hermite).
  TrackState predict(const TrackState& a, const TrackState* b, double t) const;

  const ContinuationCounts& counts() const { return counts_; }
  const ContinuationOptions& options() const { return options_; }
  const RootFamily& family() const { return family_; }

 private:
  bool acceptable(const TrackState& from, const TrackState& predicted, const TrackState& got,
                  const RationalForm& form, double* ratio) const;

  const RootFamily& family_;
  ContinuationOptions options_;
  ModeTracker tracker_;
  mutable ContinuationCounts counts_;
};

}  // namespace ccflutter::stability
