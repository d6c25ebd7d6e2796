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

Candidate make_candidate(const MatrixXd& A, std::complex<double> p, VectorXcd v, int modes,
                         double norm_a) {
  v.normalize();
  Candidate c;
  c.p = p;
  c.residual = (A.cast<std::complex<double>>() * v - p * v).norm() / norm_a;
  c.z = v.head(modes);
  const double zn = c.z.norm();
  if (zn > 0) c.z /= zn;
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
      out.candidates.push_back(make_candidate(A, p, es.eigenvectors().col(k), n, norm_a));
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
    out.candidates.push_back(make_candidate(A, p, Q.cast<std::complex<double>>() * full, n, norm_a));
  }
  return out;
}

}  // namespace ccflutter::stability
