#include "ccflutter/stability/root_locus.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "ccflutter/core/error.hpp"

namespace ccflutter::stability {

using Eigen::VectorXcd;

RootSet roots_in_form_coordinates(const ModalSystem& system, double velocity,
                                  const std::optional<NeutralSubspace>& neutral,
                                  const RationalForm& form) {
  RootSet set = solve_roots(system, velocity, neutral);
  for (auto& c : set.candidates) {
    c.z = form.form_vector(c.p, c.z);
    c.residual = rational_residual(form, c.p, c.z);
  }
  return set;
}

AirspeedFamily::AirspeedFamily(const AeroelasticModel& model)
    : model_(model), neutral_(neutral_subspace(model)) {}

RationalForm AirspeedFamily::form(double velocity) const {
  return rational_form(model_.modal_system(velocity, 1.0, false), neutral_, velocity);
}

RationalForm AirspeedFamily::form_with_derivative(double velocity) const {
  return rational_form(model_.modal_system_derivative(velocity, 1.0, {1.0, 0.0}, false), neutral_,
                       velocity, 1.0);
}

RootSet AirspeedFamily::roots(double velocity, const RationalForm& form) const {
  return roots_in_form_coordinates(model_.modal_system(velocity), velocity, neutral_, form);
}

DensityFamily::DensityFamily(const AeroelasticModel& model, double velocity)
    : model_(model), neutral_(neutral_subspace(model)), velocity_(velocity) {}

RationalForm DensityFamily::form(double s) const {
  return rational_form(model_.modal_system(velocity_, s * s, false), neutral_, velocity_);
}

RationalForm DensityFamily::form_with_derivative(double s) const {
  return rational_form(model_.modal_system_derivative(velocity_, s * s, {0.0, 2.0 * s}, false),
                       neutral_, velocity_, 0.0);
}

RootSet DensityFamily::roots(double s, const RationalForm& form) const {
  return roots_in_form_coordinates(model_.modal_system(velocity_, s * s), velocity_, neutral_, form);
}

namespace {

double lowest_elastic_frequency(const AeroelasticModel& m) {
  const Eigen::VectorXd w = m.natural_frequencies();
  double lowest = 0;
  for (int i = m.rigid_modes(); i < w.size(); ++i)
    if (w(i) > 0) lowest = lowest == 0 ? w(i) : std::min(lowest, w(i));
  return lowest > 0 ? lowest : 1.0;
}

}  // namespace

RootLocus::RootLocus(const AeroelasticModel& model, std::vector<double> velocities)
    : model_(model),
      velocities_(std::move(velocities)),
      neutral_(neutral_subspace(model)),
      family_(model),
      scale_(1e-3 * lowest_elastic_frequency(model)) {
  if (velocities_.empty()) throw Error("no airspeeds to analyse");
  for (std::size_t k = 1; k < velocities_.size(); ++k)
    if (!(velocities_[k] > velocities_[k - 1])) throw Error("airspeeds must be strictly increasing");
  const auto& modes = model.structure().basis.modes;
  const int rigid = model.rigid_modes(), n = model.modes();
  if (rigid > 0) {
    labels_.push_back("SP");
    natural_.push_back(0.0);
  }
  for (int i = rigid; i < n; ++i) {
    labels_.push_back(modes[i].label);
    natural_.push_back(modes[i].frequency);
  }

  const double v0 = velocities_.front(), v1 = velocities_.back(), range = v1 - v0;
  TrackState start = start_at_first_airspeed();
  ContinuationOptions o;
  o.t_begin = v0;
  o.t_end = v1;
  o.scale = scale_;
  o.max_step = range > 0 ? range / 8 : 1.0;
  o.min_step = range > 0 ? 1e-7 * range : 1.0;
  o.parity = true;
  o.accuracy = model.definition().tracking.step_accuracy;
  o.eigen_every_step = model.definition().solver == SolverKind::Full;
  continuation_ = std::make_unique<Continuation>(family_, o, model.definition().tracking);
  knots_ = continuation_->run(std::move(start));
  // Real positive roots at the sweep start (untracked unstable roots are among them): the
  // eigenvalues of one eigen solve; the vector of each from the null space of the form there.
  {
    const ModalSystem system = model.modal_system(v0);
    ++start_counts_.eigen_solves;
    const RationalForm form = family_.form(v0);
    for (Complex p : state_eigenvalues(system, v0, neutral_)) {
      if (!(is_real_root(p) && p.real() > 0)) continue;
      Eigen::MatrixXcd T;
      form.evaluate(Complex(p.real(), 0.0), T);
      const Eigen::JacobiSVD<Eigen::MatrixXd> svd(T.real(), Eigen::ComputeFullV);
      Candidate c;
      c.p = p.real();
      c.z = svd.matrixV().col(T.cols() - 1).cast<Complex>();
      c.residual = rational_residual(form, c.p, c.z);
      start_roots_.candidates.push_back(std::move(c));
    }
  }

  // The output airspeeds: each from its knot interval (never part of the continuation).
  for (double v : velocities_) {
    const std::size_t k = interval(v);
    const TrackState& a = knots_[k];
    const TrackState& b = knots_[std::min(k + 1, knots_.size() - 1)];
    std::optional<TrackState> s;
    if (v == a.t) s = a;
    else if (v == b.t) s = b;
    else s = continuation_->evaluate(a, b, v, -1, false);
    if (!s) throw NumericalError(fmt::format("the tracked roots could not be found at V = {}", v));
    for (std::size_t i = 0; i < s->roots.size(); ++i) {
      s->confidence[i] = std::min(a.confidence[i], b.confidence[i]);
      s->flagged[i] = std::max(a.flagged[i], b.flagged[i]);
    }
    s->t = v;
    states_.push_back(std::move(*s));
  }
}

TrackState RootLocus::start_at_first_airspeed() {
  const double v0 = velocities_.front();
  const DensityFamily density(model_, v0);
  const double s0 = std::sqrt(kStartDensityFactor);
  const RationalForm form = density.form(s0);
  const auto& modes = model_.structure().basis.modes;
  const int rigid = model_.rigid_modes(), n = model_.modes();
  const TrackingOptions& tracking = model_.definition().tracking;

  // Near vacuum the elastic roots sit at i omega_i with modal vector e_i, and the short period
  // at the double zero root of the free rigid body: Newton, and the pair solver at p = 0.
  TrackState s;
  s.t = s0;
  bool ok = true;
  if (rigid > 0) {
    const RootPair sp = solve_pair(form, 0.0, scale_, 1e-2 * lowest_elastic_frequency(model_));
    ++start_counts_.pair_solves;
    ok = sp.converged() && sp.polished;
    if (ok && sp.discriminant > 0)
      s.roots.push_back(TrackedRoot::real_pair(sp.roots[0].p, sp.roots[0].z, sp.roots[1].p, sp.roots[1].z));
    else if (ok)
      s.roots.push_back(TrackedRoot::single(sp.roots[0].p, sp.roots[0].z));
  }
  for (int i = rigid; i < n && ok; ++i) {
    VectorXcd e = VectorXcd::Zero(n);
    e(i) = 1.0;
    const double w = modes[i].frequency;
    const NewtonRoot r = newton_root(form, Complex(0.0, w), e, {false, 0.05 * w, 12, scale_});
    ++start_counts_.newton_solves;
    ok = r.converged() && r.p.imag() > 0.5 * w;
    if (ok) s.roots.push_back(TrackedRoot::single(r.p, r.z));
  }
  // Two elastic modes with one root (equal in-vacuo frequencies): the eigen path sorts them out.
  for (std::size_t i = 0; ok && i < s.roots.size(); ++i)
    for (std::size_t k = 0; k < i; ++k)
      if (std::abs(s.roots[i].p - s.roots[k].p) <= 1e-9 * std::abs(s.roots[i].p)) ok = false;
  if (!ok) {
    std::vector<std::pair<double, int>> expected;
    for (int i = rigid; i < n; ++i) expected.emplace_back(modes[i].frequency, i);
    const ModeTracker tracker(tracking, 1e3 * scale_);
    ++start_counts_.eigen_solves;
    s = tracker.start(density.roots(s0, form), s0, expected, rigid > 0 ? 1 : 0, n);
  }
  s.confidence.assign(s.roots.size(), 1.0);
  s.flagged.assign(s.roots.size(), 0);
  s.notes = form.notes;

  ContinuationOptions o;
  o.t_begin = s0;
  o.t_end = 1.0;
  o.scale = scale_;
  o.max_step = 0.25;
  o.min_step = 1e-7;
  o.accuracy = tracking.step_accuracy;
  o.eigen_every_step = model_.definition().solver == SolverKind::Full;
  Continuation continuation(density, o, tracking);
  std::vector<TrackState> knots = continuation.run(std::move(s));
  start_counts_.add(continuation.counts());
  TrackState last = std::move(knots.back());
  last.t = v0;
  for (auto& r : last.roots) r.has_derivative = false;  // slopes in s, not in V
  return last;
}

std::size_t RootLocus::interval(double v) const {
  if (knots_.size() < 2) return 0;
  const auto it = std::upper_bound(knots_.begin(), knots_.end(), v,
                                   [](double x, const TrackState& s) { return x < s.t; });
  const auto k = static_cast<std::size_t>(std::max<std::ptrdiff_t>(it - knots_.begin() - 1, 0));
  return std::min(k, knots_.size() - 2);
}

std::optional<TrackedRoot> RootLocus::at(std::size_t k, int mode, double v, bool slopes) const {
  const TrackState& a = knots_[k];
  const TrackState& b = knots_[std::min(k + 1, knots_.size() - 1)];
  const auto s = continuation_->evaluate(a, b, v, mode, slopes);
  if (!s) return std::nullopt;
  return s->roots[static_cast<std::size_t>(mode)];
}

std::optional<double> RootLocus::transition(std::size_t k, int mode, double* center) const {
  const auto key = std::make_pair(k, mode);
  auto it = transitions_.find(key);
  if (it == transitions_.end()) {
    const TrackState& a = knots_[k];
    const TrackState& b = knots_[k + 1];
    double m = 0.0;
    const auto t = continuation_->transition(
        a, b, mode, kEventTolerance * std::max(std::abs(a.t), std::abs(b.t)), &m);
    it = transitions_.emplace(key, t ? std::optional<std::pair<double, double>>({*t, m}) : std::nullopt).first;
  }
  if (!it->second) return std::nullopt;
  if (center) *center = it->second->second;
  return it->second->first;
}

RootSet RootLocus::roots(double v) const { return family_.roots(v, family_.form(v)); }

ContinuationCounts RootLocus::counts() const {
  ContinuationCounts c = start_counts_;
  if (continuation_) c.add(continuation_->counts());
  return c;
}

}  // namespace ccflutter::stability
