#pragma once
// The mode at each stability crossing (issue 15 item 6): what flutters, not only where. For every
// crossing of a case, the root of its mode at the refined crossing airspeed (RootLocus::at, never
// the nearest output airspeed) gives the modal vector z, and the retained mode shapes turn it into
// the wing's motion along the span, q(s, t) = Re(x(s) e^{p t}):
//
//   x_full = Phi_full z      (nodal [w, w', phi] of every node, root included; rigid body motion
//                             of an aircraft included: w_root = w0 - y_w theta0, phi_root = theta0 cos)
//   bending(s_i) = w_i / b   (semichords; b = chord / 2 normal to the EA, or the section's b)
//   twist(s_i)   = phi_i     (rad, nose up +)
//
// normalised so that the largest of |bending| and |twist| over the nodes is 1 at phase 0. The
// modal participation of retained mode i is |z_i|^2 / sum |z_k|^2: the share of the structural
// kinetic energy (the modes are mass-normalised).
//
// Divergence crossings have p = 0. A cantilever or a section takes the static vector of T(0)
// itself. A free aircraft's modal vector z = Z(p) z~ is singular at p = 0 (roots.hpp: the neutral
// pair is divided out), so its divergence shape keeps the elastic coordinates z~_2.. of the static
// vector and no rigid-body part (`rigid_body_known` false). An onset at the first airspeed has
// the unstable real root there, p > 0, and a full vector.

#include <complex>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "ccflutter/stability/aeroelastic_system.hpp"
#include "ccflutter/stability/case_result.hpp"
#include "ccflutter/stability/root_locus.hpp"

namespace ccflutter::stability {

/// Computes the crossing modes of a case (stored in CaseResult::crossing_modes).
struct CrossingModeFinder {
  const RootLocus& locus;
  const AeroelasticModel& model;

  /// One shape per crossing that has one, in crossing order; `notes` gets a line for each
  /// crossing whose root cannot be evaluated (no shape then).
  std::vector<CrossingMode> operator()(const std::vector<Crossing>& crossings,
                                       std::vector<std::string>& notes) const;

  /// The shape of crossing `crossing` (its index in the crossings table). Throws Error when the
  /// root of its mode cannot be evaluated there.
  CrossingMode shape(const Crossing& c, int crossing) const;
};

/// The physical shape of modal vector z (nM entries) on the model's nodes, normalised as the
/// file comment says: fills station, bending, twist, plunge, pitch and rescales z (modal).
void fill_shape(const AeroelasticModel& model, CrossingMode& shape);

}  // namespace ccflutter::stability
