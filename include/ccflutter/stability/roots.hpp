#pragma once
// Eigenvalues of the state matrix of Eq. 18 and the candidates for structural roots.
//
// A free aircraft without gravity has a double zero root at every speed (altitude, and the
// steady-climb direction: forces depend only on theta0 - w0'/V), a 2x2 Jordan block that floating
// point splits into +-sqrt(eps)-sized roots (MODEL.md §4). Its invariant subspace is known
// exactly, so it is deflated by an orthogonal similarity and never reported.

#include <complex>
#include <vector>

#include <Eigen/Dense>

#include "ccflutter/stability/aeroelastic_system.hpp"

namespace ccflutter::stability {

/// One eigenvalue of the state matrix in the closed upper half plane (one per conjugate pair).
struct Candidate {
  std::complex<double> p;  ///< eigenvalue [rad/s]
  Eigen::VectorXcd z;      ///< modal part of the eigenvector, unit 2-norm
  double residual = 0.0;   ///< ||A v - p v|| / (||A|| ||v||) of the full eigenvector
  bool is_real() const { return p.imag() == 0.0; }
};

struct RootSet {
  std::vector<Candidate> candidates;
  AirspeedNotes notes;
};

/// Neutral (altitude and climb) subspace of an aircraft's state, in modal coordinates.
struct NeutralSubspace {
  Eigen::VectorXd plunge;  ///< modal coordinates of a unit rigid plunge
  Eigen::VectorXd pitch;   ///< modal coordinates of a unit rigid pitch
};

/// Null for cantilevers and sections.
std::optional<NeutralSubspace> neutral_subspace(const AeroelasticModel& model);

/// All roots of the state matrix (minus the neutral pair), with their modal parts.
RootSet solve_roots(const ModalSystem& system, double velocity,
                    const std::optional<NeutralSubspace>& neutral);

}  // namespace ccflutter::stability
