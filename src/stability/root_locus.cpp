#include "ccflutter/stability/root_locus.hpp"

#include <algorithm>
#include <cmath>

#include "ccflutter/core/error.hpp"

namespace ccflutter::stability {

namespace {

double frequency_scale(const AeroelasticModel& m) {
  const Eigen::VectorXd w = m.natural_frequencies();
  double scale = 0;
  for (int i = m.rigid_modes(); i < w.size(); ++i) scale = scale == 0 ? w(i) : std::min(scale, w(i));
  return scale > 0 ? scale : 1.0;
}

}  // namespace

RootLocus::RootLocus(const AeroelasticModel& model, std::vector<double> velocities)
    : model_(model),
      velocities_(std::move(velocities)),
      neutral_(neutral_subspace(model)),
      tracker_(model.definition().tracking, frequency_scale(model)) {
  if (velocities_.empty()) throw Error("no airspeeds to analyse");
  eval_ = [this](double v) { return solve_roots(model_.modal_system(v), v, neutral_); };

  const auto& modes = model.structure().basis.modes;
  const int rigid = model.rigid_modes(), n = model.modes();
  std::vector<std::pair<double, int>> expected;
  if (rigid > 0) {
    labels_.push_back("SP");
    natural_.push_back(0.0);
  }
  for (int i = rigid; i < n; ++i) {
    expected.emplace_back(modes[i].frequency, i);
    labels_.push_back(modes[i].label);
    natural_.push_back(modes[i].frequency);
  }

  // Start from the in-vacuo modes: continue the air density from ~0 to its value at V0.
  const double v0 = velocities_.front();
  const RootEvaluator by_density = [this, v0](double log_factor) {
    return solve_roots(model_.modal_system(v0, std::pow(10.0, log_factor)), v0, neutral_);
  };
  double t = -kContinuationDecades;
  TrackState s = tracker_.start(by_density(t), t, expected, rigid > 0 ? 1 : 0, n);
  while (t < 0) {
    // Quarter decades: the short period grows like sqrt(density) from zero, by 1.33 a step.
    t = std::min(0.0, t + kContinuationStep);
    s = tracker_.advance(by_density, s, nullptr, t);
  }
  s.t = v0;
  states_.push_back(std::move(s));
  for (std::size_t k = 1; k < velocities_.size(); ++k) {
    const TrackState* before = k >= 2 ? &states_[k - 2] : nullptr;
    TrackState next = tracker_.advance(eval_, states_[k - 1], before, velocities_[k]);
    states_.push_back(std::move(next));
  }
}

TrackedRoot RootLocus::at(int mode, double v) const {
  auto it = std::upper_bound(velocities_.begin(), velocities_.end(), v);
  std::size_t k = it == velocities_.begin() ? 0 : static_cast<std::size_t>(it - velocities_.begin()) - 1;
  if (velocities_[k] == v) return states_[k].roots[mode];
  const TrackState* before = k >= 1 ? &states_[k - 1] : nullptr;
  return tracker_.advance(eval_, states_[k], before, v).roots[mode];
}

}  // namespace ccflutter::stability
