#pragma once
// Eigenvalues of the state matrix of Eq. 18 and the candidates for structural roots.
//
// A free aircraft without gravity has a double zero root at every speed (altitude, and the
// steady-climb direction: forces depend only on theta0 - w0'/V), a 2x2 Jordan block that floating
// point splits into +-sqrt(eps)-sized roots (MODEL.md §4). Its invariant subspace is known
// exactly, so it is deflated by an orthogonal similarity and never reported.

#include <complex>
#include <optional>
#include <vector>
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

/// The modal system as an n x n rational matrix with its aerodynamic states grouped by pole
/// (exact for a diagonal aero state matrix): T(p) = p^2 M + p C + K
/// - sum_j (R1_j + p R2_j) / (p - lambda_j), R_j = sum over the states at lambda_j of F[:,k] G[k,:].
struct RationalForm {
  Eigen::MatrixXd M, C, K;
  std::vector<double> poles;
  std::vector<Eigen::MatrixXd> R1, R2;
  AirspeedNotes notes;  ///< of the modal system it came from
  int modes() const { return static_cast<int>(M.rows()); }
  /// T(p) and dT/dp (any complex Eigen matrix type, sized n x n on return).
  template <class Matrix>
  void evaluate(std::complex<double> p, Matrix& T, Matrix& dT) const;
};

/// Null when the aero state matrix is not diagonal.
std::optional<RationalForm> rational_form(const ModalSystem& system);

/// One root of the rational eigenproblem T(p) z = 0, found by Newton from (p0, z0).
struct NewtonRoot {
  bool converged = false;
  std::complex<double> p;
  Eigen::VectorXcd z;     ///< unit norm
  double residual = 0.0;  ///< ||T(p) z|| / ||T(p)||_F
  int iterations = 0;
};

/// Newton on [T(p) z; z0^H z - 1] = 0 (Ruhe's nonlinear-eigenvalue Newton). `real_root` keeps p
/// real; the iteration gives up when p moves more than `max_move` from p0.
NewtonRoot newton_root(const RationalForm& form, std::complex<double> p0, const Eigen::VectorXcd& z0,
                       bool real_root, double max_move, int max_iterations = 8);

/// Polish a root found by the eigensolver (Newton on the rational form, kept only when it settles
/// within 1e-6 relative): accurate to rounding whatever the size of the state matrix.
void polish_root(const RationalForm& form, std::complex<double>& p, Eigen::VectorXcd& z);

/// A sign that changes exactly when a real root of the state matrix crosses zero (a
/// divergence-type crossing), from the rational form at p = 0: sign det T(0) = (-1)^(number of
/// real roots in the right half plane) for a cantilever or section; for an aircraft the exact
/// double zero of the neutral pair is divided out first (det T(p) = p^2 g(p) det Z^-1, and g(0) is
/// the determinant of T(0) with its plunge and pitch columns replaced by their first-order terms
/// along the altitude and climb directions). O(n^3), no eigen solve.
bool zero_crossing_sign(const RationalForm& form, double velocity,
                        const std::optional<NeutralSubspace>& neutral);

}  // namespace ccflutter::stability
