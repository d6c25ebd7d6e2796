#include "ccflutter/stability/roots.hpp"

#include <algorithm>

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

/// The state matrix with the neutral pair deflated: Q^T A Q = [A11 A12; 0 A22] with span(Q1)
/// the invariant neutral subspace v1 = unit plunge displacement, v2 = unit pitch with the plunge
/// rate V that keeps the angle of attack zero (A v1 = 0, A v2 = V |plunge| v1).
struct Deflated {
  Eigen::HouseholderQR<MatrixXd> qr;
  MatrixXd B;  // Q^T A Q
};

Deflated deflate(const MatrixXd& A, int n, double velocity, const NeutralSubspace& neutral) {
  const int dim = static_cast<int>(A.rows());
  MatrixXd W = MatrixXd::Zero(dim, 2);
  W.col(0).head(n) = neutral.plunge;
  W.col(1).head(n) = neutral.pitch;
  W.col(1).segment(n, n) = velocity * neutral.plunge;
  Deflated d{Eigen::HouseholderQR<MatrixXd>(W), MatrixXd()};
  d.B = d.qr.householderQ().adjoint() * A;
  d.B = d.B * d.qr.householderQ();
  return d;
}

Candidate make_candidate(const MatrixXd& A, Complex p, VectorXcd v, int modes, double norm_a) {
  v.normalize();
  Candidate c;
  c.p = p;
  c.residual = (A.cast<Complex>() * v - p * v).norm() / norm_a;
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

  const Deflated d = deflate(A, n, velocity, *neutral);
  const MatrixXd Q = d.qr.householderQ();
  const MatrixXd& B = d.B;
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
        make_candidate(A, p, Q.cast<std::complex<double>>() * full, n, norm_a));
  }
  return out;
}

std::optional<RationalForm> rational_form(const ModalSystem& s) {
  if (!s.A.isDiagonal(0.0)) return std::nullopt;
  RationalForm f{s.M, s.C, s.K, {}, {}, {}, s.notes};
  const int n = s.modes();
  for (int k = 0; k < s.states(); ++k) {
    const double pole = s.A(k, k);
    const auto it = std::find(f.poles.begin(), f.poles.end(), pole);
    const std::size_t j = static_cast<std::size_t>(it - f.poles.begin());
    if (it == f.poles.end()) {
      f.poles.push_back(pole);
      f.R1.push_back(MatrixXd::Zero(n, n));
      f.R2.push_back(MatrixXd::Zero(n, n));
    }
    f.R1[j].noalias() += s.F.col(k) * s.G1.row(k);
    f.R2[j].noalias() += s.F.col(k) * s.G2.row(k);
  }
  return f;
}

template <class Matrix>
void RationalForm::evaluate(Complex p, Matrix& T, Matrix& dT) const {
  // T = p^2 M + p C + K - sum c_j R1_j - sum p c_j R2_j, c_j = 1/(p - lambda_j), built from real
  // matrices times complex scalars (real and imaginary parts separately, no complex temporaries).
  const auto add = [](Matrix& X, Complex a, const MatrixXd& R) {
    X.real().noalias() += a.real() * R;
    X.imag().noalias() += a.imag() * R;
  };
  T.setZero(modes(), modes());
  dT.setZero(modes(), modes());
  add(T, p * p, M);
  add(T, p, C);
  T.real() += K;
  add(dT, 2.0 * p, M);
  dT.real() += C;
  for (std::size_t j = 0; j < poles.size(); ++j) {
    const Complex c = 1.0 / (p - poles[j]);
    add(T, -c, R1[j]);
    add(T, -p * c, R2[j]);
    add(dT, c * c, R1[j]);  // d/dp of -(R1 + p R2) c = -R2 c + (R1 + p R2) c^2
    add(dT, p * c * c - c, R2[j]);
  }
}

namespace {

/// Newton with matrices of at most MaxN modes on the stack (no heap traffic in the hot path).
template <int MaxN>
NewtonRoot newton(const RationalForm& form, Complex p0, const VectorXcd& z0, bool real_root,
                  double max_move, int max_iterations) {
  using Mat = Eigen::Matrix<Complex, Eigen::Dynamic, Eigen::Dynamic, 0, MaxN, MaxN>;
  using Big = Eigen::Matrix<Complex, Eigen::Dynamic, Eigen::Dynamic, 0, MaxN + 1, MaxN + 1>;
  using Vec = Eigen::Matrix<Complex, Eigen::Dynamic, 1, 0, MaxN + 1, 1>;
  const int n = form.modes();
  NewtonRoot r;
  r.p = p0;
  Vec z = z0 / z0.norm();
  const Vec w = z;  // normalisation w^H z = 1
  Mat T(n, n), dT(n, n);
  Big J(n + 1, n + 1);
  Vec rhs(n + 1);
  for (r.iterations = 1; r.iterations <= max_iterations; ++r.iterations) {
    form.evaluate(r.p, T, dT);
    J.topLeftCorner(n, n) = T;
    J.topRightCorner(n, 1) = dT * z;
    J.bottomLeftCorner(1, n) = w.adjoint();
    J(n, n) = 0.0;
    rhs.head(n) = -T * z;
    rhs(n) = 1.0 - w.dot(z);
    const Vec step = J.partialPivLu().solve(rhs);
    z += step.head(n);
    Complex dp = step(n);
    if (real_root) dp = dp.real();
    r.p += dp;
    if (!std::isfinite(std::abs(r.p)) || std::abs(r.p - p0) > max_move) return r;
    if (std::abs(dp) <= 1e-14 * std::max(1.0, std::abs(r.p))) {
      r.converged = true;
      break;
    }
  }
  if (!r.converged) return r;
  if (real_root) r.p = Complex(r.p.real(), 0.0);
  if (r.p.imag() < 0) {
    r.p = std::conj(r.p);
    z = z.conjugate();
  }
  z /= z.norm();
  form.evaluate(r.p, T, dT);
  r.residual = (T * z).norm() / std::max(T.norm(), 1e-300);
  r.z = z;
  return r;
}

}  // namespace

NewtonRoot newton_root(const RationalForm& form, std::complex<double> p0, const Eigen::VectorXcd& z0,
                       bool real_root, double max_move, int max_iterations) {
  // Stack storage for the usual few modes; heap beyond.
  if (form.modes() <= 8) return newton<8>(form, p0, z0, real_root, max_move, max_iterations);
  return newton<Eigen::Dynamic>(form, p0, z0, real_root, max_move, max_iterations);
}

void polish_root(const RationalForm& form, std::complex<double>& p, Eigen::VectorXcd& z) {
  const bool real = p.imag() == 0.0;
  const NewtonRoot r = newton_root(form, p, z, real, 1e-6 * std::max(1.0, std::abs(p)), 6);
  if (!r.converged) return;
  p = r.p;
  z = r.z;
}

bool zero_crossing_sign(const RationalForm& f, double velocity,
                        const std::optional<NeutralSubspace>& neutral) {
  // At p = 0 (lambda_j < 0): T(0) = K + sum R1_j / lambda_j, T'(0) = C + sum R1_j / lambda_j^2
  // + sum R2_j / lambda_j.
  MatrixXd T0 = f.K, dT0 = f.C;
  for (std::size_t j = 0; j < f.poles.size(); ++j) {
    T0 += f.R1[j] / f.poles[j];
    dT0 += f.R1[j] / (f.poles[j] * f.poles[j]) + f.R2[j] / f.poles[j];
  }
  if (neutral) {
    // Altitude: T(p) U = p a(p), a = (pM + C - sum R2_j/(p - lambda_j)) U. Climb: T(p) P + V a(p)
    // = p b(p), b(0) = T'(0) P + V a'(0), a'(0) = (M + sum R2_j / lambda_j^2) U.
    const Eigen::VectorXd& U = neutral->plunge;
    MatrixXd a0 = f.C, da0 = f.M;
    for (std::size_t j = 0; j < f.poles.size(); ++j) {
      a0 += f.R2[j] / f.poles[j];
      da0 += f.R2[j] / (f.poles[j] * f.poles[j]);
    }
    T0.col(0) = a0 * U;  // the rigid coordinates are the first two modes (PL, PT)
    T0.col(1) = dT0 * neutral->pitch + velocity * (da0 * U);
  }
  return Eigen::PartialPivLU<MatrixXd>(T0).determinant() < 0;
}

}  // namespace ccflutter::stability
