#pragma once
// Two-node beam element of MODEL.md §1: Hermite cubic bending, linear torsion, consistent
// mass, CG-offset inertial coupling. Element DOFs [w1, w1', phi1, w2, w2', phi2].

#include <Eigen/Dense>

namespace ccflutter::structure {

using ElementMatrix = Eigen::Matrix<double, 6, 6>;
using ElementShape = Eigen::Matrix<double, 3, 6>;  ///< rows w, w', phi

struct BeamSection {
  double mass_per_length;     ///< m
  double inertia_per_length;  ///< I_theta about the EA
  double static_moment;       ///< S = m x_theta b (CG aft of the EA)
  double EI, GJ;
};

struct BeamElementMatrices {
  ElementMatrix stiffness_bending;  ///< EI part
  ElementMatrix stiffness_torsion;  ///< GJ part
  ElementMatrix mass;
  ElementMatrix stiffness() const { return stiffness_bending + stiffness_torsion; }
};

BeamElementMatrices beam_element(double length, const BeamSection& section);

/// Values of w, w' and phi at xi = s/length in [0, 1] per element DOF.
ElementShape element_shape(double length, double xi);

}  // namespace ccflutter::structure
