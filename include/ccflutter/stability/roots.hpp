#pragma once
// Roots of the aeroelastic system at one parameter value (MODEL.md §4).
//
// Each retained root solves the n x n rational eigenproblem T(p) z = 0 of the modal system,
//   T(p) = p^2 M + p C + K - sum_j Q_j / (p - lambda_j),
// with one term per aerodynamic pole lambda_j (exact for a diagonal aero state matrix). Newton on
// T(p) continues a root from a nearby one; the eigenvalues of the first-order state matrix of
// Eq. 18 (all roots at once) are the fallback and the check.
//
// A free aircraft without gravity has a double zero root at every speed (altitude, and the
// steady-climb direction: forces depend only on theta0 - w0'/V), a 2x2 Jordan block that floating
// point splits into +-sqrt(eps)-sized roots (MODEL.md §4). It is divided out exactly: the
// "deflated" form replaces the plunge and pitch columns of T(p) so that det T(p) = p^2 det T~(p)
// / det[U, P, e_2, ...]; T~ has every root of T except the neutral pair, and its vectors z~ map
// to modal vectors by z = Z(p) z~, Z(p) = [U/p, (P + V U/p)/p, e_2, ..., e_n-1].

#include <complex>
#include <limits>
#include <optional>
#include <vector>

#include <Eigen/Dense>

#include "ccflutter/stability/aeroelastic_system.hpp"
#include "ccflutter/stability/numerics.hpp"

namespace ccflutter::stability {

using Complex = std::complex<double>;

/// One eigenvalue in the closed upper half plane (one per conjugate pair) with its vector.
struct Candidate {
  Complex p;             ///< eigenvalue [rad/s]
  Eigen::VectorXcd z;    ///< modal part of the eigenvector (form coordinates once mapped), unit norm
  double residual = 0.0;  ///< relative residual (state matrix, or rational_residual once mapped)
  bool is_real() const { return is_real_root(p); }
};

struct RootSet {
  std::vector<Candidate> candidates;
  AirspeedNotes notes;
};

/// Neutral (altitude and climb) subspace of an aircraft's state, in modal coordinates.
struct NeutralSubspace {
  Eigen::VectorXd plunge;  ///< U: modal coordinates of a unit rigid plunge
  Eigen::VectorXd pitch;   ///< P: modal coordinates of a unit rigid pitch
};

/// Null for cantilevers and sections.
std::optional<NeutralSubspace> neutral_subspace(const AeroelasticModel& model);

/// All roots of the state matrix (minus the neutral pair), with their modal parts. Throws
/// NumericalError when the state matrix is not finite or the eigen solve fails.
RootSet solve_roots(const ModalSystem& system, double velocity,
                    const std::optional<NeutralSubspace>& neutral);

/// The eigenvalues of the state matrix in the closed upper half plane (minus the neutral pair),
/// without vectors (a third of the cost of solve_roots). Throws as solve_roots.
std::vector<Complex> state_eigenvalues(const ModalSystem& system, double velocity,
                                       const std::optional<NeutralSubspace>& neutral);

/// d/dt of the matrices of a rational form along its family's parameter t (airspeed, or the
/// density parameter of the start): exact, from the forward-mode (Dual) construction of the form.
struct FormDerivative {
  Eigen::MatrixXd M, C, K;          ///< dM/dt, dC/dt, dK/dt
  std::vector<double> poles;        ///< d lambda_j / dt
  std::vector<Eigen::MatrixXd> Q;   ///< dQ_j / dt
  bool finite() const;
};

/// The modal system as an n x n rational matrix function (see the file comment).
struct RationalForm {
  Eigen::MatrixXd M, C, K;
  std::vector<double> poles;        ///< lambda_j < 0 [rad/s]
  std::vector<Eigen::MatrixXd> Q;   ///< residues, n x n
  AirspeedNotes notes;              ///< of the modal system it came from
  /// Deflated aircraft form: the neutral pair divided out (columns 0 and 1 replaced).
  bool deflated = false;
  double velocity = 0.0;            ///< V of a deflated form [ft/s or m/s]
  Eigen::VectorXd plunge, pitch;    ///< U, P of a deflated form
  /// The matrices' derivatives along the family parameter, when built with them.
  std::optional<FormDerivative> derivative;

  int modes() const { return static_cast<int>(M.rows()); }
  bool finite() const;
  /// T(p) (any complex Eigen matrix type, sized n x n on return).
  template <class Matrix>
  void evaluate(Complex p, Matrix& T) const;
  /// T(p) and dT/dp.
  template <class Matrix>
  void evaluate(Complex p, Matrix& T, Matrix& dT) const;
  /// T(p), dT/dp and d2T/dp2.
  template <class Matrix>
  void evaluate(Complex p, Matrix& T, Matrix& dT, Matrix& d2T) const;
  /// T_t(p) = dT/dt at fixed p (the form must carry its derivative; throws std::logic_error
  /// otherwise): p^2 M' + p C' + K' - sum_j [Q_j' / (p - lambda_j) + Q_j lambda_j' / (p - lambda_j)^2].
  template <class Matrix>
  void evaluate_derivative(Complex p, Matrix& Tt) const;
  /// Modal vector z = Z(p) z~ of a root of a deflated form (z~ itself otherwise), unit norm.
  Eigen::VectorXcd modal_vector(Complex p, const Eigen::VectorXcd& form_vector) const;
  /// Inverse of modal_vector: the form vector of a modal vector (p != 0), unit norm.
  Eigen::VectorXcd form_vector(Complex p, const Eigen::VectorXcd& modal_vector) const;
};

/// The rational form of a modal system; `neutral` given: deflated at airspeed `velocity`.
/// Throws NumericalError when the aero state matrix is not diagonal or a matrix is not finite.
RationalForm rational_form(const ModalSystem& system, const std::optional<NeutralSubspace>& neutral,
                           double velocity);

/// The same form with its exact derivative along t: `derivative` is the modal system built on
/// Dual numbers (AeroelasticModel::modal_system_derivative), `velocity_rate` = dV/dt (1 for the
/// airspeed, 0 for the density; the deflated columns hold V).
RationalForm rational_form(const ModalSystem& system, const ModalSystemT<Dual>& derivative,
                           const std::optional<NeutralSubspace>& neutral, double velocity,
                           double velocity_rate);
/// The same from the Dual system alone: the form's values are its value parts (the same
/// operations as rational_form(system, ...) on the value parts; equal to rounding: small
/// products may sum in another order) and one build instead of two (the continuation's path).
RationalForm rational_form(const ModalSystemT<Dual>& system, const std::optional<NeutralSubspace>& neutral,
                           double velocity, double velocity_rate);

/// ||T(p) z|| / (||T(p)||_F ||z||): the relative residual of a root, the one number reported
/// as a root's residual.
double rational_residual(const RationalForm& form, Complex p, const Eigen::VectorXcd& z);

struct NewtonOptions {
  bool real = false;  ///< keep p real (real roots: T(p) is real there)
  double max_move = std::numeric_limits<double>::infinity();  ///< give up beyond |p - p0| [rad/s]
  int max_iterations = 12;
  double scale = 1.0;  ///< [rad/s] floor of |p| in the relative step test (roots near zero)
  /// Compute the left vector y (NewtonRoot::y, for root_derivative); false leaves y empty and
  /// saves the last factorisation.
  bool left_vector = true;
};

/// One root of T(p) z = 0 found by Newton from (p0, z0).
struct NewtonRoot {
  Convergence status = Convergence::MaxIterations;
  Complex p;              ///< in the closed upper half plane
  Eigen::VectorXcd z;     ///< right vector, unit norm
  Eigen::VectorXcd y;     ///< left vector, y^H T'(p) z = 1 (the derivative of p is -y^H dT z); empty
                          ///< when NewtonOptions::left_vector is false
  double residual = 0.0;  ///< rational_residual at (p, z)
  int iterations = 0;
  bool converged() const { return status == Convergence::Converged; }
};

/// Newton on [T(p) z; z0^H z - 1] = 0 (Ruhe's nonlinear-eigenvalue Newton). Converged when the
/// step in p is below 1e-13 max(|p|, scale) or the relative residual |T z| / (|T|_F |z|) is at
/// rounding level (1e-14); gives up (status MaxIterations) after max_iterations or when p moves
/// more than max_move, and reports NotFinite on overflow.
NewtonRoot newton_root(const RationalForm& form, Complex p0, const Eigen::VectorXcd& z0,
                       const NewtonOptions& options = {});

/// d p / d t of a simple root of T(p; t): -y^H T_t z, with T_t z from the form at t + delta
/// (`shifted`): (T(p; t + delta) z - T(p; t) z) / delta (forms without a derivative).
Complex root_derivative(const RationalForm& form, const RationalForm& shifted, double delta,
                        const NewtonRoot& root);

/// d p / d t = -y^H T_t(p) z of a simple root with the form's exact derivative (the form must
/// carry it: rational_form(system, derivative, ...)).
Complex root_derivative(const RationalForm& form, const NewtonRoot& root);

/// The two roots of a real double root about to form (a complex pair meeting the real axis, or
/// two real roots meeting): by Newton for the stationary point m of the bordered scalar g(p) of
/// [T(p) b; c^T 0] on the real axis (b, c the left and right singular vectors of the smallest
/// singular value of T at the guess), d from the quadratic model g ~ g''/2 ((p - m)^2 - d), then
/// each root polished by newton_root (real Newton for d > 0, complex for d < 0) when they are far
/// enough apart to separate. `max_move` bounds |m - center_guess|.
struct RootPair {
  Convergence status = Convergence::MaxIterations;
  double center = 0.0;        ///< m = (p1 + p2) / 2 [rad/s]
  double discriminant = 0.0;  ///< d = ((p1 - p2) / 2)^2: > 0 real pair m +- sqrt(d), < 0 complex
  bool polished = false;      ///< roots[] converged (center, discriminant from them)
  NewtonRoot roots[2];        ///< d > 0: larger, smaller real root; d < 0: roots[0] complex
  bool converged() const { return status == Convergence::Converged; }
};
RootPair solve_pair(const RationalForm& form, double center_guess, double scale, double max_move);

/// Every root of a form with invertible M (not deflated) from its linearisation, state
/// [z, p z, z / (p - lambda_j)]; roots hidden at a pole (no modal part) are dropped. For tests and
/// synthetic families.
RootSet all_roots(const RationalForm& form);

/// Sign of det T(0) (true: negative) from the signs of the LU factors (no overflow whatever n).
/// It changes exactly when a real root crosses zero (a divergence-type crossing); of a deflated
/// form, without the neutral pair.
bool zero_crossing_sign(const RationalForm& form);

/// det T(0) / prod_i ||row_i of T(0)|| (in [-1, 1] by Hadamard's inequality): a smooth scalar
/// whose zero is where a real root crosses zero.
double scaled_zero_determinant(const RationalForm& form);

/// The unit vector of the (near) null space of T(0), by one step of inverse iteration.
Eigen::VectorXd zero_root_vector(const RationalForm& form);

}  // namespace ccflutter::stability
