#include "ccflutter/stability/roots.hpp"

#include "ccflutter/core/error.hpp"

namespace ccflutter::stability {

std::optional<NeutralSubspace> neutral_subspace(const AeroelasticModel& model) {
  const auto& s = model.structure();
  if (s.model.support != structure::Support::Aircraft) return std::nullopt;
  // The retained modes are M-orthonormal and span both rigid motions: coordinates = Phi^T M v.
  const Eigen::MatrixXd phi_m = s.basis.shapes.transpose() * s.model.mass;
  return NeutralSubspace{phi_m * s.model.rigid_plunge, phi_m * s.model.rigid_pitch};
}

namespace {

using Eigen::MatrixXcd;
using Eigen::MatrixXd;
using Eigen::VectorXcd;

using Complex = std::complex<double>;

/// T(p) = p^2 M + p C + K - F (pI - A)^-1 (G1 + p G2) and dT/dp, for a diagonal aero A.
void rational_matrix(const ModalSystem& s, Complex p, MatrixXcd& T, MatrixXcd& dT) {
  const Eigen::VectorXcd d = (p - s.A.diagonal().array().cast<Complex>()).inverse().matrix();
  const MatrixXcd G = s.G1.cast<Complex>() + p * s.G2.cast<Complex>();
  const MatrixXcd FD = s.F.cast<Complex>() * d.asDiagonal();
  T = p * p * s.M.cast<Complex>() + p * s.C.cast<Complex>() + s.K.cast<Complex>() - FD * G;
  dT = 2.0 * p * s.M.cast<Complex>() + s.C.cast<Complex>() +
       FD * d.asDiagonal() * G - FD * s.G2.cast<Complex>();
}

/// Newton on T(p) z = 0 with the normalisation z0^H z = 1 (Ruhe's nonlinear eigenvalue Newton):
/// makes a root accurate to rounding in the n x n rational form, independent of the size of the
/// state matrix it came from. Keeps the eigensolver's value when Newton does not settle quickly
/// onto a nearby root (a root that is ill-conditioned there, e.g. at a pair split).
void polish(const ModalSystem& s, Candidate& c) {
  const int n = s.modes();
  if (!s.A.isDiagonal(0.0)) return;
  Complex p = c.p;
  VectorXcd z = c.z;
  const VectorXcd z0 = c.z;
  MatrixXcd T(n, n), dT(n, n), J(n + 1, n + 1);
  for (int it = 0; it < 6; ++it) {
    rational_matrix(s, p, T, dT);
    J.topLeftCorner(n, n) = T;
    J.topRightCorner(n, 1) = dT * z;
    J.bottomLeftCorner(1, n) = z0.adjoint();
    J(n, n) = 0.0;
    VectorXcd rhs(n + 1);
    rhs.head(n) = -T * z;
    rhs(n) = 1.0 - z0.dot(z);
    const VectorXcd step = J.fullPivLu().solve(rhs);
    z += step.head(n);
    Complex dp = step(n);
    if (c.is_real()) dp = dp.real();
    p += dp;
    if (!std::isfinite(std::abs(p)) || std::abs(p - c.p) > 1e-6 * std::max(1.0, std::abs(c.p)))
      return;
    if (std::abs(dp) <= 1e-15 * std::max(1.0, std::abs(p))) break;
  }
  c.p = c.is_real() ? Complex(p.real(), 0.0) : p;
  if (c.p.imag() < 0) c.p = std::conj(c.p);
  c.z = z / z.norm();
}

Candidate make_candidate(const MatrixXd& A, Complex p, VectorXcd v, int modes, double norm_a,
                         const ModalSystem& system) {
  v.normalize();
  Candidate c;
  c.p = p;
  c.residual = (A.cast<Complex>() * v - p * v).norm() / norm_a;
  c.z = v.head(modes);
  const double zn = c.z.norm();
  if (zn > 0) c.z /= zn;
  if (zn > 0) polish(system, c);
  return c;
}

}  // namespace

RootSet solve_roots(const ModalSystem& system, double velocity,
                    const std::optional<NeutralSubspace>& neutral) {
  const MatrixXd A = AeroelasticModel::state_matrix(system);
  const int n = system.modes(), dim = static_cast<int>(A.rows());
  const double norm_a = A.norm();
  RootSet out;
  out.notes = system.notes;

  if (!neutral) {
    Eigen::EigenSolver<MatrixXd> es(A, true);
    if (es.info() != Eigen::Success) throw NumericalError("eigen solve of the state matrix failed");
    for (int k = 0; k < dim; ++k) {
      const std::complex<double> p = es.eigenvalues()(k);
      if (p.imag() < 0) continue;
      out.candidates.push_back(make_candidate(A, p, es.eigenvectors().col(k), n, norm_a, system));
    }
    return out;
  }

  // Invariant neutral subspace: v1 = unit plunge displacement; v2 = unit pitch with the plunge
  // rate V that keeps the angle of attack zero (A v1 = 0, A v2 = V |plunge| v1).
  MatrixXd W = MatrixXd::Zero(dim, 2);
  W.col(0).head(n) = neutral->plunge;
  W.col(1).head(n) = neutral->pitch;
  W.col(1).segment(n, n) = velocity * neutral->plunge;
  const Eigen::HouseholderQR<MatrixXd> qr(W);
  const MatrixXd Q = qr.householderQ();
  const MatrixXd B = Q.transpose() * A * Q;
  const MatrixXd A11 = B.topLeftCorner(2, 2), A12 = B.topRightCorner(2, dim - 2);
  Eigen::EigenSolver<MatrixXd> es(B.bottomRightCorner(dim - 2, dim - 2), true);
  if (es.info() != Eigen::Success) throw NumericalError("eigen solve of the state matrix failed");
  for (int k = 0; k < dim - 2; ++k) {
    const std::complex<double> p = es.eigenvalues()(k);
    if (p.imag() < 0) continue;
    const VectorXcd y = es.eigenvectors().col(k);
    // Back to the full state: [u; y] with (p I - A11) u = A12 y.
    const Eigen::Matrix2cd shifted = p * Eigen::Matrix2cd::Identity() - A11.cast<std::complex<double>>();
    VectorXcd full(dim);
    full.head(2) = shifted.fullPivLu().solve(A12.cast<std::complex<double>>() * y);
    full.tail(dim - 2) = y;
    out.candidates.push_back(
        make_candidate(A, p, Q.cast<std::complex<double>>() * full, n, norm_a, system));
  }
  return out;
}

}  // namespace ccflutter::stability
