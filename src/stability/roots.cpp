#include "ccflutter/stability/roots.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "ccflutter/core/error.hpp"

namespace ccflutter::stability {

using Eigen::MatrixXcd;
using Eigen::MatrixXd;
using Eigen::VectorXcd;
using Eigen::VectorXd;

std::optional<NeutralSubspace> neutral_subspace(const AeroelasticModel& model) {
  const auto& s = model.structure();
  if (s.model.support != structure::Support::Aircraft) return std::nullopt;
  // The retained modes are M-orthonormal and span both rigid motions: coordinates = Phi^T M v.
  const MatrixXd phi_m = s.basis.shapes.transpose() * s.model.mass;
  return NeutralSubspace{phi_m * s.model.rigid_plunge, phi_m * s.model.rigid_pitch};
}

// ------------------------------------------------------------------ state-matrix eigen solve

namespace {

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
  const VectorXcd av = (A * v.real()).cast<Complex>() + Complex(0, 1) * (A * v.imag()).cast<Complex>();
  c.residual = (av - p * v).norm() / norm_a;
  c.z = v.head(modes);
  const double zn = c.z.norm();
  if (zn > 0) c.z /= zn;
  return c;
}

/// Adds an eigenvalue of the upper half plane; a complex pair split only by rounding (a double
/// real root) is added as two real roots, so that both roots of a real pair are candidates.
void add_candidate(RootSet& out, Candidate c) {
  if (c.p.imag() != 0.0 && is_real_root(c.p)) {
    c.p = c.p.real();
    out.candidates.push_back(c);
  }
  out.candidates.push_back(std::move(c));
}

void check_finite(const MatrixXd& A, double velocity) {
  if (!A.allFinite())
    throw NumericalError(fmt::format(
        "the state matrix at V = {} has non-finite entries (overflow: check the air density, "
        "airspeeds and airfoil slopes)",
        velocity));
}

template <class Solver>
void check_eigenvalues(const Solver& es, double velocity) {
  if (es.info() != Eigen::Success)
    throw NumericalError(fmt::format("eigen solve of the state matrix at V = {} failed", velocity));
  if (!es.eigenvalues().allFinite())
    throw NumericalError(fmt::format(
        "the eigenvalues of the state matrix at V = {} overflow (check the air density, airspeeds "
        "and airfoil slopes)",
        velocity));
}

/// D^-1 A D with D a diagonal of powers of 2 that balances the row and column norms (LAPACK's
/// dgebal without permutations; exact in floating point). Returns D.
VectorXd balance(MatrixXd& A) {
  const Eigen::Index n = A.rows();
  VectorXd d = VectorXd::Ones(n);
  bool done = false;
  for (int sweep = 0; sweep < 100 && !done; ++sweep) {
    done = true;
    for (Eigen::Index i = 0; i < n; ++i) {
      double c = A.col(i).cwiseAbs().sum() - std::abs(A(i, i));
      double r = A.row(i).cwiseAbs().sum() - std::abs(A(i, i));
      if (!(c > 0) || !(r > 0)) continue;
      const double before = c + r;
      double f = 1.0;
      while (c < 0.5 * r) c *= 2.0, r *= 0.5, f *= 2.0;
      while (c >= 2.0 * r) c *= 0.5, r *= 2.0, f *= 0.5;
      if (c + r >= 0.95 * before) continue;
      done = false;
      d(i) *= f;
      A.row(i) /= f;
      A.col(i) *= f;
    }
  }
  return d;
}

struct Eigenpairs {
  Eigen::VectorXcd values;
  Eigen::MatrixXcd vectors;  ///< empty unless asked for
};

/// The eigenvalues (and vectors) of A. Eigen's QR iteration does not balance; where it does not
/// converge it is run again on the balanced matrix (vectors mapped back by D).
Eigenpairs eigenpairs(const MatrixXd& A, bool vectors, double velocity) {
  Eigen::EigenSolver<MatrixXd> es(A, vectors);
  if (es.info() == Eigen::Success) {
    check_eigenvalues(es, velocity);
    return {es.eigenvalues(), vectors ? Eigen::MatrixXcd(es.eigenvectors()) : Eigen::MatrixXcd()};
  }
  MatrixXd B = A;
  const VectorXd d = balance(B);
  es.compute(B, vectors);
  check_eigenvalues(es, velocity);
  Eigenpairs out{es.eigenvalues(), Eigen::MatrixXcd()};
  if (vectors) out.vectors = d.cast<Complex>().asDiagonal() * es.eigenvectors();
  return out;
}

}  // namespace

RootSet solve_roots(const ModalSystem& system, double velocity,
                    const std::optional<NeutralSubspace>& neutral) {
  const MatrixXd A = AeroelasticModel::state_matrix(system);
  check_finite(A, velocity);
  const int n = system.modes(), dim = static_cast<int>(A.rows());
  const double norm_a = std::max(A.norm(), 1e-300);
  RootSet out;
  out.notes = system.notes;

  if (!neutral) {
    const Eigenpairs es = eigenpairs(A, true, velocity);
    for (int k = 0; k < dim; ++k) {
      const Complex p = es.values(k);
      if (p.imag() < 0) continue;
      add_candidate(out, make_candidate(A, p, es.vectors.col(k), n, norm_a));
    }
    return out;
  }

  const Deflated d = deflate(A, n, velocity, *neutral);
  const MatrixXd Q = d.qr.householderQ();
  const MatrixXd& B = d.B;
  const MatrixXd A11 = B.topLeftCorner(2, 2), A12 = B.topRightCorner(2, dim - 2);
  const Eigenpairs es = eigenpairs(B.bottomRightCorner(dim - 2, dim - 2), true, velocity);
  for (int k = 0; k < dim - 2; ++k) {
    const Complex p = es.values(k);
    if (p.imag() < 0) continue;
    const VectorXcd y = es.vectors.col(k);
    // Back to the full state: [u; y] with (p I - A11) u = A12 y.
    const Eigen::Matrix2cd shifted = p * Eigen::Matrix2cd::Identity() - A11.cast<Complex>();
    VectorXcd full(dim);
    full.head(2) = shifted.fullPivLu().solve(A12.cast<Complex>() * y);
    full.tail(dim - 2) = y;
    add_candidate(out, make_candidate(A, p, Q.cast<Complex>() * full, n, norm_a));
  }
  return out;
}

std::vector<Complex> state_eigenvalues(const ModalSystem& system, double velocity,
                                       const std::optional<NeutralSubspace>& neutral) {
  const MatrixXd A = AeroelasticModel::state_matrix(system);
  check_finite(A, velocity);
  const int n = system.modes();
  const MatrixXd B = neutral ? deflate(A, n, velocity, *neutral).B.bottomRightCorner(A.rows() - 2, A.rows() - 2).eval() : A;
  const Eigenpairs es = eigenpairs(B, false, velocity);
  std::vector<Complex> out;
  for (Eigen::Index k = 0; k < es.values.size(); ++k)
    if (es.values(k).imag() >= 0) out.push_back(es.values(k));
  return out;
}

// ------------------------------------------------------------------ the rational form

namespace {

/// Every matrix and pole of a rational form (or of its derivative) is finite.
template <class Form>
bool matrices_finite(const Form& f) {
  if (!f.M.allFinite() || !f.C.allFinite() || !f.K.allFinite()) return false;
  for (std::size_t j = 0; j < f.poles.size(); ++j)
    if (!std::isfinite(f.poles[j]) || !f.Q[j].allFinite()) return false;
  return true;
}

}  // namespace

bool RationalForm::finite() const { return matrices_finite(*this); }

namespace {

/// The matrices of a rational form in scalar S (Dual: with their derivatives).
template <class S>
struct FormParts {
  using Matrix = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;
  Matrix M, C, K;
  std::vector<S> poles;
  std::vector<Matrix> Q;
};

template <class S>
FormParts<S> form_parts(const ModalSystemT<S>& s, const std::optional<NeutralSubspace>& neutral,
                        S velocity) {
  using Matrix = typename FormParts<S>::Matrix;
  const int n = s.modes();
  // Group the states by pole: R1_j = sum F[:,k] G1[k,:], R2_j = sum F[:,k] G2[k,:] over the states
  // k at lambda_j, so that T(p) = p^2 M + p C + K - sum_j (R1_j + p R2_j) / (p - lambda_j).
  std::vector<S> poles;
  std::vector<Matrix> R1, R2;
  const std::size_t expected = s.block_poles.empty() ? 8 : s.block_poles.size();
  poles.reserve(expected);
  R1.reserve(expected);
  R2.reserve(expected);
  // Poles are grouped by value (equal values have equal derivatives: the same formula).
  const auto find_pole = [&](const S& pole) {
    return std::find_if(poles.begin(), poles.end(), [&](const S& q) { return value(q) == value(pole); });
  };
  if (!s.block_poles.empty()) {
    // Aggregated layout (F = [I ... I], A = diag(lambda_j I)): R_j are the blocks of G.
    for (std::size_t b = 0; b < s.block_poles.size(); ++b) {
      const auto rows = static_cast<Eigen::Index>(b) * n;
      const auto it = find_pole(s.block_poles[b]);
      if (it == poles.end()) {
        poles.push_back(s.block_poles[b]);
        R1.emplace_back(s.G1.middleRows(rows, n));
        R2.emplace_back(s.G2.middleRows(rows, n));
      } else {
        R1[it - poles.begin()] += s.G1.middleRows(rows, n);
        R2[it - poles.begin()] += s.G2.middleRows(rows, n);
      }
    }
  } else {
    if (!Eigen::MatrixXd(values(s.A)).isDiagonal(0.0))
      throw NumericalError("the aerodynamic state matrix is not diagonal (no rational form)");
    for (int k = 0; k < s.states(); ++k) {
      const auto it = find_pole(s.A(k, k));
      std::size_t j = static_cast<std::size_t>(it - poles.begin());
      if (it == poles.end()) {
        poles.push_back(s.A(k, k));
        R1.push_back(Matrix::Zero(n, n));
        R2.push_back(Matrix::Zero(n, n));
        j = poles.size() - 1;
      }
      R1[j].noalias() += s.F.col(k) * s.G1.row(k);
      R2[j].noalias() += s.F.col(k) * s.G2.row(k);
    }
  }
  FormParts<S> f;
  f.M = s.M;
  f.C = s.C;
  f.K = s.K;
  if (neutral) {
    // Columns of the altitude and climb directions divided by p (file comment):
    //   a(p) = T(p) U / p = p M U + C U - sum R2_j U / (p - lambda_j)        (K U = R1_j U = 0)
    //   b(p) = (T(p) P + V a(p)) / p = p M P + C P + V M U - sum R2_j P / (p - lambda_j)
    // (the climb has no angle of attack: K P + V C U = 0 and R1_j P + V R2_j U = 0).
    using Vector = Eigen::Matrix<S, Eigen::Dynamic, 1>;
    const Vector U = neutral->plunge.cast<S>();
    const Vector P = neutral->pitch.cast<S>();
    f.K.col(0) = s.C * U;
    f.K.col(1) = s.C * P + velocity * (s.M * U);
    f.C.col(0) = s.M * U;
    f.C.col(1) = s.M * P;
    f.M.col(0).setZero();
    f.M.col(1).setZero();
    for (std::size_t j = 0; j < poles.size(); ++j) {
      R1[j].col(0).noalias() = R2[j] * U;
      R1[j].col(1).noalias() = R2[j] * P;
      R2[j].col(0).setZero();
      R2[j].col(1).setZero();
    }
  }
  // (R1 + p R2) / (p - lambda) = R2 + (R1 + lambda R2) / (p - lambda).
  f.poles = poles;
  f.Q.reserve(poles.size());
  for (std::size_t j = 0; j < poles.size(); ++j) {
    f.K -= R2[j];
    R1[j] += poles[j] * R2[j];
    f.Q.push_back(std::move(R1[j]));
  }
  return f;
}

void check_form_finite(const RationalForm& f, double velocity) {
  if (!f.finite())
    throw NumericalError(fmt::format(
        "the aeroelastic matrices at V = {} have non-finite entries (overflow: check the air "
        "density, airspeeds and airfoil slopes)",
        velocity));
}

}  // namespace

RationalForm rational_form(const ModalSystem& s, const std::optional<NeutralSubspace>& neutral,
                           double velocity) {
  FormParts<double> parts = form_parts(s, neutral, velocity);
  RationalForm f;
  f.M = std::move(parts.M);
  f.C = std::move(parts.C);
  f.K = std::move(parts.K);
  f.poles = std::move(parts.poles);
  f.Q = std::move(parts.Q);
  f.notes = s.notes;
  if (neutral) {
    f.deflated = true;
    f.velocity = velocity;
    f.plunge = neutral->plunge;
    f.pitch = neutral->pitch;
  }
  check_form_finite(f, velocity);
  return f;
}

namespace {

/// The derivative parts of a form built on Dual numbers.
FormDerivative derivative_of(const FormParts<Dual>& d, double velocity) {
  FormDerivative t;
  t.M = derivatives(d.M);
  t.C = derivatives(d.C);
  t.K = derivatives(d.K);
  for (std::size_t j = 0; j < d.poles.size(); ++j) {
    t.poles.push_back(d.poles[j].d);
    t.Q.emplace_back(derivatives(d.Q[j]));
  }
  if (!t.finite())
    throw NumericalError(fmt::format(
        "the derivative of the aeroelastic matrices at V = {} has non-finite entries",
        velocity));
  return t;
}

}  // namespace

RationalForm rational_form(const ModalSystem& s, const ModalSystemT<Dual>& derivative,
                           const std::optional<NeutralSubspace>& neutral, double velocity,
                           double velocity_rate) {
  RationalForm f = rational_form(s, neutral, velocity);
  const FormParts<Dual> d = form_parts(derivative, neutral, Dual(velocity, velocity_rate));
  if (d.poles.size() != f.poles.size())
    throw std::logic_error("rational_form: the derivative system has other poles");
  f.derivative = derivative_of(d, velocity);
  return f;
}

RationalForm rational_form(const ModalSystemT<Dual>& system, const std::optional<NeutralSubspace>& neutral,
                           double velocity, double velocity_rate) {
  const FormParts<Dual> d = form_parts(system, neutral, Dual(velocity, velocity_rate));
  RationalForm f;
  f.M = values(d.M);
  f.C = values(d.C);
  f.K = values(d.K);
  for (std::size_t j = 0; j < d.poles.size(); ++j) {
    f.poles.push_back(d.poles[j].v);
    f.Q.emplace_back(values(d.Q[j]));
  }
  f.notes = system.notes;
  if (neutral) {
    f.deflated = true;
    f.velocity = velocity;
    f.plunge = neutral->plunge;
    f.pitch = neutral->pitch;
  }
  check_form_finite(f, velocity);
  f.derivative = derivative_of(d, velocity);
  return f;
}

bool FormDerivative::finite() const { return matrices_finite(*this); }

namespace {

/// 1 / d without the library's complex division (d = p - lambda is finite and nonzero here).
inline Complex inverse(Complex d) { return std::conj(d) / std::norm(d); }

template <class Matrix>
void add_scaled(Matrix& X, Complex a, const MatrixXd& R) {
  X.real().noalias() += a.real() * R;
  X.imag().noalias() += a.imag() * R;
}

}  // namespace

template <class Matrix>
void RationalForm::evaluate(Complex p, Matrix& T) const {
  T.setZero(modes(), modes());
  add_scaled(T, p * p, M);
  add_scaled(T, p, C);
  T.real() += K;
  for (std::size_t j = 0; j < poles.size(); ++j) add_scaled(T, -inverse(p - poles[j]), Q[j]);
}

template <class Matrix>
void RationalForm::evaluate(Complex p, Matrix& T, Matrix& dT) const {
  T.setZero(modes(), modes());
  dT.setZero(modes(), modes());
  add_scaled(T, p * p, M);
  add_scaled(T, p, C);
  T.real() += K;
  add_scaled(dT, 2.0 * p, M);
  dT.real() += C;
  for (std::size_t j = 0; j < poles.size(); ++j) {
    const Complex c = inverse(p - poles[j]);
    add_scaled(T, -c, Q[j]);
    add_scaled(dT, c * c, Q[j]);
  }
}

template <class Matrix>
void RationalForm::evaluate(Complex p, Matrix& T, Matrix& dT, Matrix& d2T) const {
  evaluate(p, T, dT);
  d2T.setZero(modes(), modes());
  d2T.real() += 2.0 * M;
  for (std::size_t j = 0; j < poles.size(); ++j) {
    const Complex c = inverse(p - poles[j]);
    add_scaled(d2T, -2.0 * c * c * c, Q[j]);
  }
}

template <class Matrix>
void RationalForm::evaluate_derivative(Complex p, Matrix& Tt) const {
  if (!derivative) throw std::logic_error("RationalForm::evaluate_derivative: the form has no derivative");
  const FormDerivative& d = *derivative;
  // T_t = p^2 M' + p C' + K' - sum_j [Q_j' / (p - lambda_j) + Q_j lambda_j' / (p - lambda_j)^2].
  Tt.setZero(modes(), modes());
  add_scaled(Tt, p * p, d.M);
  add_scaled(Tt, p, d.C);
  Tt.real() += d.K;
  for (std::size_t j = 0; j < poles.size(); ++j) {
    const Complex c = inverse(p - poles[j]);
    add_scaled(Tt, -c, d.Q[j]);
    add_scaled(Tt, -c * c * d.poles[j], Q[j]);
  }
}

using SmallMatrix = Eigen::Matrix<Complex, Eigen::Dynamic, Eigen::Dynamic, 0, 8, 8>;
template void RationalForm::evaluate_derivative(Complex, MatrixXcd&) const;
template void RationalForm::evaluate_derivative(Complex, SmallMatrix&) const;
template void RationalForm::evaluate(Complex, MatrixXcd&) const;
template void RationalForm::evaluate(Complex, MatrixXcd&, MatrixXcd&) const;
template void RationalForm::evaluate(Complex, MatrixXcd&, MatrixXcd&, MatrixXcd&) const;
template void RationalForm::evaluate(Complex, SmallMatrix&) const;
template void RationalForm::evaluate(Complex, SmallMatrix&, SmallMatrix&) const;

namespace {

/// Z(p) of a deflated form (file comment of roots.hpp).
MatrixXcd change_of_variables(const RationalForm& f, Complex p) {
  const int n = f.modes();
  MatrixXcd Z = MatrixXcd::Identity(n, n);
  Z.col(0) = f.plunge.cast<Complex>() / p;
  Z.col(1) = (f.pitch.cast<Complex>() + f.velocity * f.plunge.cast<Complex>() / p) / p;
  return Z;
}

VectorXcd unit(VectorXcd v) {
  const double norm = v.norm();
  if (norm > 0 && std::isfinite(norm)) v /= norm;
  return v;
}

}  // namespace

VectorXcd RationalForm::modal_vector(Complex p, const VectorXcd& form_vector) const {
  if (!deflated || p == 0.0) return unit(form_vector);
  return unit(change_of_variables(*this, p) * form_vector);
}

VectorXcd RationalForm::form_vector(Complex p, const VectorXcd& modal_vector) const {
  if (!deflated || p == 0.0) return unit(modal_vector);
  return unit(change_of_variables(*this, p).partialPivLu().solve(modal_vector));
}

namespace {

template <class Mat>
double residual_with(const RationalForm& form, Complex p, const VectorXcd& z) {
  Mat T;
  form.evaluate(p, T);
  const double denominator = T.norm() * z.norm();
  return denominator > 0 ? (T * z).norm() / denominator : 0.0;
}

}  // namespace

double rational_residual(const RationalForm& form, Complex p, const VectorXcd& z) {
  return form.modes() <= 8 ? residual_with<SmallMatrix>(form, p, z) : residual_with<MatrixXcd>(form, p, z);
}

// ------------------------------------------------------------------ Newton on T(p)

namespace {

constexpr double kStepTolerance = 1e-13;
constexpr double kResidualTolerance = 1e-14;

/// a b without the library's complex multiplication (no NaN recovery branch: the caller checks
/// the results for finiteness).
inline Complex mul(Complex a, Complex b) {
  return {a.real() * b.real() - a.imag() * b.imag(), a.real() * b.imag() + a.imag() * b.real()};
}

/// One complex number as a vector of two doubles (re, im): a product with a real scalar is one
/// vector multiply (GCC and Clang vector extensions; 16 bytes, SSE2 on x86-64).
using Pair = double __attribute__((vector_size(16)));
struct PairBox {  // a Pair as a class type (for std::vector)
  Pair v;
};

/// T(p) and T'(p) of a form as sums of its real matrices M, C, K, Q_1, ..., Q_J with the complex
/// coefficients p^2, p, 1, -1/(p - lambda_j) (derivatives 2p, 1, 0, 1/(p - lambda_j)^2). Entry by
/// entry, the sum over the terms accumulates in registers (two Pairs: T and T'), the terms added
/// in the order M, C, K, Q_1, ...; the form's matrices are read in place (nothing copied).
class StackedForm {
 public:
  explicit StackedForm(const RationalForm& f)
      : f_(f), size_(static_cast<Eigen::Index>(f.modes()) * f.modes()), terms_(3 + f.poles.size()) {
    if (terms_ > kInline) {
      heap_matrices_.resize(terms_);
      heap_coefficients_.resize(2 * terms_);
    }
    const double** m = matrices();
    m[0] = f.M.data();
    m[1] = f.C.data();
    m[2] = f.K.data();
    for (std::size_t j = 0; j < f.poles.size(); ++j) m[3 + j] = f.Q[j].data();
  }

  /// T(p) into t and T'(p) into dt (n x n, column-major, contiguous).
  void evaluate(Complex p, Complex* t, Complex* dt) {
    Pair* c = coefficients();  // c[2k]: coefficient of term k in T, c[2k + 1]: in T'
    const Complex p2 = p * p;
    c[0] = Pair{p2.real(), p2.imag()};
    c[1] = Pair{2.0 * p.real(), 2.0 * p.imag()};
    c[2] = Pair{p.real(), p.imag()};
    c[3] = Pair{1.0, 0.0};
    c[4] = Pair{1.0, 0.0};
    c[5] = Pair{0.0, 0.0};
    for (std::size_t j = 0; j < f_.poles.size(); ++j) {
      const Complex q = inverse(p - f_.poles[j]), q2 = mul(q, q);
      c[2 * (3 + j)] = Pair{-q.real(), -q.imag()};
      c[2 * (3 + j) + 1] = Pair{q2.real(), q2.imag()};
    }
    const double* const* m = matrices();
    for (Eigen::Index e = 0; e < size_; ++e) {
      Pair te{0.0, 0.0}, de{0.0, 0.0};
      for (std::size_t k = 0; k < terms_; ++k) {
        const double x = m[k][e];
        te += c[2 * k] * x;
        de += c[2 * k + 1] * x;
      }
      t[e] = Complex(te[0], te[1]);
      dt[e] = Complex(de[0], de[1]);
    }
  }

 private:
  static constexpr std::size_t kInline = 24;  ///< terms held without allocation (21 poles)
  const double** matrices() { return heap_matrices_.empty() ? inline_matrices_ : heap_matrices_.data(); }
  Pair* coefficients() {
    return heap_coefficients_.empty() ? inline_coefficients_ : &heap_coefficients_.front().v;
  }

  const RationalForm& f_;
  Eigen::Index size_;
  std::size_t terms_;
  const double* inline_matrices_[kInline];
  Pair inline_coefficients_[2 * kInline];
  std::vector<const double*> heap_matrices_;
  std::vector<PairBox> heap_coefficients_;
};

/// LU factors with partial pivoting of a small complex matrix, pivots chosen by |a|^2 (the
/// same order as |a|, without a hypot per entry); solves with the matrix and its adjoint.
template <class Mat, class Vec>
class SmallLU {
 public:
  explicit SmallLU(const Mat& a) : lu_(a), perm_(a.rows()), inverse_diagonal_(a.rows()) {
    const Eigen::Index n = a.rows();
    for (Eigen::Index i = 0; i < n; ++i) perm_(i) = static_cast<int>(i);
    for (Eigen::Index k = 0; k < n; ++k) {
      Eigen::Index pivot = k;
      double best = std::norm(lu_(k, k));
      for (Eigen::Index i = k + 1; i < n; ++i)
        if (std::norm(lu_(i, k)) > best) best = std::norm(lu_(pivot = i, k));
      if (pivot != k) {
        lu_.row(k).swap(lu_.row(pivot));
        std::swap(perm_(k), perm_(pivot));
      }
      // 1/a as conj(a)/|a|^2 (no library complex division); inf/NaN on a zero pivot: the solves say so.
      const Complex pivot_inverse = std::conj(lu_(k, k)) / std::norm(lu_(k, k));
      inverse_diagonal_(k) = pivot_inverse;
      for (Eigen::Index i = k + 1; i < n; ++i) {
        const Complex l = mul(lu_(i, k), pivot_inverse);
        lu_(i, k) = l;
        for (Eigen::Index j = k + 1; j < n; ++j) lu_(i, j) -= mul(l, lu_(k, j));
      }
    }
  }

  /// x with A x = b.
  Vec solve(const Vec& b) const {
    const Eigen::Index n = lu_.rows();
    Vec x(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      Complex v = b(perm_(i));
      for (Eigen::Index j = 0; j < i; ++j) v -= mul(lu_(i, j), x(j));
      x(i) = v;
    }
    for (Eigen::Index i = n - 1; i >= 0; --i) {
      Complex v = x(i);
      for (Eigen::Index j = i + 1; j < n; ++j) v -= mul(lu_(i, j), x(j));
      x(i) = mul(v, inverse_diagonal_(i));
    }
    return x;
  }

  /// x with A^H x = e_last (P A = L U, so A^H = U^H L^H P).
  Vec solve_adjoint_last() const {
    const Eigen::Index n = lu_.rows();
    Vec w(n);
    for (Eigen::Index i = 0; i < n; ++i) {  // U^H w = e_n
      Complex v = i == n - 1 ? Complex(1.0) : Complex(0.0);
      for (Eigen::Index j = 0; j < i; ++j) v -= mul(std::conj(lu_(j, i)), w(j));
      w(i) = mul(v, std::conj(inverse_diagonal_(i)));
    }
    for (Eigen::Index i = n - 1; i >= 0; --i) {  // L^H v = w (unit diagonal)
      Complex v = w(i);
      for (Eigen::Index j = i + 1; j < n; ++j) v -= mul(std::conj(lu_(j, i)), w(j));
      w(i) = v;
    }
    Vec x(n);
    for (Eigen::Index i = 0; i < n; ++i) x(perm_(i)) = w(i);
    return x;
  }

 private:
  Mat lu_;
  Eigen::Matrix<int, Eigen::Dynamic, 1, 0, Mat::MaxRowsAtCompileTime, 1> perm_;
  Vec inverse_diagonal_;  ///< 1 / U(i, i)
};

/// Newton with matrices of at most MaxN modes on the stack (no heap traffic in the hot path).
template <int MaxN>
NewtonRoot newton(const RationalForm& form, Complex p0, const VectorXcd& z0, const NewtonOptions& o) {
  constexpr int MaxBig = MaxN == Eigen::Dynamic ? Eigen::Dynamic : MaxN + 1;
  using Mat = Eigen::Matrix<Complex, Eigen::Dynamic, Eigen::Dynamic, 0, MaxN, MaxN>;
  using Big = Eigen::Matrix<Complex, Eigen::Dynamic, Eigen::Dynamic, 0, MaxBig, MaxBig>;
  using Vec = Eigen::Matrix<Complex, Eigen::Dynamic, 1, 0, MaxBig, 1>;
  const int n = form.modes();
  NewtonRoot r;
  r.p = o.real ? Complex(p0.real(), 0.0) : p0;
  const double z0_norm = z0.norm();
  if (z0.size() != n || !(z0_norm > 0) || !std::isfinite(z0_norm) || !std::isfinite(std::abs(p0))) {
    r.status = Convergence::NotFinite;
    r.z = VectorXcd::Zero(n);
    return r;
  }
  StackedForm stacked(form);
  Vec z = z0 / z0_norm;
  const Vec w = z;  // normalisation w^H z = 1
  Mat T(n, n), dT(n, n);
  Big J(n + 1, n + 1);
  Vec rhs(n + 1), Tz(n), dTz(n);
  const auto unit_z = [&](double norm) { r.z = z.head(n) / norm; };
  bool small_step = false;
  for (int it = 0;; ++it) {
    stacked.evaluate(r.p, T.data(), dT.data());
    J.topLeftCorner(n, n) = T;
    // T z, T' z and ||T||_F in one pass over the columns.
    Tz.setZero();
    dTz.setZero();
    double t_norm2 = 0.0, z_norm2 = 0.0;
    for (int k = 0; k < n; ++k) {
      const Complex zk = z(k);
      z_norm2 += std::norm(zk);
      for (int i = 0; i < n; ++i) {
        const Complex tik = T(i, k);
        t_norm2 += std::norm(tik);
        Tz(i) += mul(tik, zk);
        dTz(i) += mul(dT(i, k), zk);
      }
    }
    const double t_norm = std::sqrt(t_norm2), z_norm = std::sqrt(z_norm2);
    double tz_norm2 = 0.0;
    for (int i = 0; i < n; ++i) tz_norm2 += std::norm(Tz(i));
    r.residual = t_norm * z_norm > 0 ? std::sqrt(tz_norm2) / (t_norm * z_norm) : 0.0;
    if (!std::isfinite(r.residual) || !std::isfinite(t_norm)) {
      r.status = Convergence::NotFinite;
      unit_z(z_norm);
      return r;
    }
    const bool converged = small_step || r.residual <= kResidualTolerance;
    if (converged && !o.left_vector) {
      r.status = Convergence::Converged;
      unit_z(z_norm);
      break;
    }
    if (!converged && it >= o.max_iterations) {
      r.status = Convergence::MaxIterations;
      unit_z(z_norm);
      return r;
    }
    for (int i = 0; i < n; ++i) {
      J(i, n) = dTz(i);
      J(n, i) = std::conj(w(i));
    }
    J(n, n) = 0.0;
    const SmallLU<Big, Vec> lu(J);
    if (converged) {
      // The left vector from the adjoint bordered system J^H [y; mu] = e_n+1
      // (T^H y = 0 and (T' z)^H y = 1 at a root).
      const Vec ym = lu.solve_adjoint_last();
      unit_z(z_norm);
      r.y = ym.head(n) * z_norm;  // keeps y^H T' z = 1 for the unit z
      r.status = ym.allFinite() ? Convergence::Converged : Convergence::NotFinite;
      break;
    }
    rhs.head(n) = -Tz;
    rhs(n) = 1.0 - w.dot(z);
    const Vec step = lu.solve(rhs);
    if (!step.allFinite()) {
      r.status = Convergence::NotFinite;
      unit_z(z_norm);
      return r;
    }
    z += step.head(n);
    Complex dp = step(n);
    if (o.real) dp = dp.real();
    r.p += dp;
    r.iterations = it + 1;
    // The tests on |.|^2 (no hypot per iteration).
    if (!std::isfinite(r.p.real()) || !std::isfinite(r.p.imag())) {
      r.status = Convergence::NotFinite;
      unit_z(z.norm());
      return r;
    }
    if (std::norm(r.p - p0) > o.max_move * o.max_move) {
      r.status = Convergence::Failed;
      unit_z(z.norm());
      return r;
    }
    const double step_limit = kStepTolerance * std::max(std::sqrt(std::norm(r.p)), o.scale);
    small_step = std::norm(dp) <= step_limit * step_limit;
  }
  if (r.status != Convergence::Converged) return r;
  if (o.real) r.p = Complex(r.p.real(), 0.0);
  if (r.p.imag() < 0) {  // the conjugate root: report the upper half plane
    r.p = std::conj(r.p);
    r.z = r.z.conjugate();
    r.y = r.y.conjugate();
  }
  return r;
}

}  // namespace

NewtonRoot newton_root(const RationalForm& form, Complex p0, const VectorXcd& z0,
                       const NewtonOptions& options) {
  // Stack storage for the usual few modes; heap beyond.
  if (form.modes() <= 8) return newton<8>(form, p0, z0, options);
  return newton<Eigen::Dynamic>(form, p0, z0, options);
}

namespace {

template <class Mat>
Complex derivative_with(const RationalForm& form, const RationalForm& shifted, double delta,
                        const NewtonRoot& root) {
  Mat T0, T1;
  form.evaluate(root.p, T0);
  shifted.evaluate(root.p, T1);
  T1 -= T0;
  const VectorXcd dTz = (T1 * root.z) / delta;
  Complex dp = -root.y.dot(dTz);  // y^H (T_t z)
  if (root.p.imag() == 0.0) dp = dp.real();
  return dp;
}

}  // namespace

Complex root_derivative(const RationalForm& form, const RationalForm& shifted, double delta,
                        const NewtonRoot& root) {
  return form.modes() <= 8 ? derivative_with<SmallMatrix>(form, shifted, delta, root)
                           : derivative_with<MatrixXcd>(form, shifted, delta, root);
}

namespace {

/// y^H A z of real n x n matrices A: sum_e A[e] w[e] over the entries, w = conj(y) z^T.
class Bilinear {
 public:
  Bilinear(const VectorXcd& y, const VectorXcd& z) : size_(y.size() * z.size()) {
    if (size_ > kInline) heap_.resize(static_cast<std::size_t>(size_));
    Pair* w = weights();
    for (Eigen::Index k = 0; k < z.size(); ++k)
      for (Eigen::Index i = 0; i < y.size(); ++i) {
        const Complex v = mul(std::conj(y(i)), z(k));
        w[i + y.size() * k] = Pair{v.real(), v.imag()};
      }
  }
  Complex operator()(const MatrixXd& A) const {
    const Pair* w = weights();
    const double* a = A.data();
    Pair sum{0.0, 0.0};
    for (Eigen::Index e = 0; e < size_; ++e) sum += w[e] * a[e];
    return {sum[0], sum[1]};
  }

 private:
  static constexpr Eigen::Index kInline = 64;
  Pair* weights() { return heap_.empty() ? inline_ : &heap_.front().v; }
  const Pair* weights() const { return heap_.empty() ? inline_ : &heap_.front().v; }
  Eigen::Index size_;
  Pair inline_[kInline];
  std::vector<PairBox> heap_;
};

}  // namespace

Complex root_derivative(const RationalForm& form, const NewtonRoot& root) {
  if (!form.derivative) throw std::logic_error("root_derivative: the form has no derivative");
  if (root.y.size() != form.modes()) throw std::logic_error("root_derivative: the root has no left vector");
  const FormDerivative& d = *form.derivative;
  const Complex p = root.p;
  const Bilinear yz(root.y, root.z);
  // y^H T_t z with T_t = p^2 M' + p C' + K' - sum_j [Q_j' c_j + Q_j lambda_j' c_j^2], c_j = 1 / (p - lambda_j)
  // (RationalForm::evaluate_derivative), one bilinear form per matrix.
  Complex ytz = mul(p * p, yz(d.M)) + mul(p, yz(d.C)) + yz(d.K);
  for (std::size_t j = 0; j < form.poles.size(); ++j) {
    const Complex c = inverse(p - form.poles[j]);
    ytz -= mul(c, yz(d.Q[j])) + mul(mul(c, c) * d.poles[j], yz(form.Q[j]));
  }
  Complex dp = -ytz;
  if (p.imag() == 0.0) dp = dp.real();
  return dp;
}

// ------------------------------------------------------------------ a pair about to form

RootPair solve_pair(const RationalForm& form, double center_guess, double scale, double max_move) {
  const int n = form.modes();
  RootPair out;
  if (!std::isfinite(center_guess)) {
    out.status = Convergence::NotFinite;
    return out;
  }
  MatrixXcd T, dT, d2T;
  // Borders from the near null space of T at the guess (left b, right c).
  form.evaluate(Complex(center_guess, 0.0), T);
  const Eigen::JacobiSVD<MatrixXd> svd(T.real(), Eigen::ComputeFullU | Eigen::ComputeFullV);
  const VectorXd b = svd.matrixU().col(n - 1), c = svd.matrixV().col(n - 1);
  if (!b.allFinite() || !c.allFinite()) {
    out.status = Convergence::NotFinite;
    return out;
  }
  MatrixXd B(n + 1, n + 1);
  VectorXd e = VectorXd::Zero(n + 1), rhs(n + 1);
  e(n) = 1.0;
  double p = center_guess, g = 0, g2 = 0;
  VectorXd x;
  // Newton on g'(p) = 0: g, g', g'' from one LU of the bordered matrix (d/dp of [T b; b^T 0]
  // [x; g] = e gives [x'; g'] = -B^-1 [T' x; 0], [x''; g''] = -B^-1 [T'' x + 2 T' x'; 0]).
  for (int it = 0; it < 40; ++it) {
    form.evaluate(Complex(p, 0.0), T, dT, d2T);
    B.topLeftCorner(n, n) = T.real();
    B.topRightCorner(n, 1) = b;
    B.bottomLeftCorner(1, n) = c.transpose();
    B(n, n) = 0.0;
    const Eigen::PartialPivLU<MatrixXd> lu(B);
    const VectorXd s0 = lu.solve(e);
    x = s0.head(n);
    g = s0(n);
    rhs.head(n) = -(dT.real() * x);
    rhs(n) = 0.0;
    const VectorXd s1 = lu.solve(rhs);
    rhs.head(n) = -(d2T.real() * x + 2.0 * dT.real() * s1.head(n));
    const VectorXd s2 = lu.solve(rhs);
    g2 = s2(n);
    const double step = -s1(n) / g2;
    if (!std::isfinite(step) || !std::isfinite(g)) {
      out.status = Convergence::NotFinite;
      return out;
    }
    p += step;
    if (std::abs(p - center_guess) > max_move) {
      out.status = Convergence::Failed;
      return out;
    }
    if (std::abs(step) <= kStepTolerance * std::max(std::abs(p), scale)) {
      out.status = Convergence::Converged;
      break;
    }
  }
  if (out.status != Convergence::Converged) return out;
  out.center = p;
  out.discriminant = -2.0 * g / g2;
  // Polish the two roots where they are apart enough for Newton to tell them apart.
  const double half = std::sqrt(std::abs(out.discriminant));
  if (half <= 1e-7 * std::max(std::abs(p), scale)) return out;
  const VectorXcd z0 = x.cast<Complex>();
  if (out.discriminant > 0) {
    NewtonOptions o{true, 0.75 * half, 12, scale};
    out.roots[0] = newton_root(form, p + half, z0, o);
    out.roots[1] = newton_root(form, p - half, z0, o);
    const auto& r0 = out.roots[0];
    const auto& r1 = out.roots[1];
    if (r0.converged() && r1.converged() && r0.p.real() - r1.p.real() > 0.5 * half) {
      out.polished = true;
      out.center = 0.5 * (r0.p.real() + r1.p.real());
      out.discriminant = std::pow(0.5 * (r0.p.real() - r1.p.real()), 2);
    }
  } else {
    NewtonOptions o{false, 0.75 * half, 12, scale};
    out.roots[0] = newton_root(form, Complex(p, half), z0, o);
    const auto& r0 = out.roots[0];
    if (r0.converged() && r0.p.imag() > 0.25 * half) {
      out.polished = true;
      out.center = r0.p.real();
      out.discriminant = -r0.p.imag() * r0.p.imag();
    }
  }
  return out;
}

// ------------------------------------------------------------------ every root at once

RootSet all_roots(const RationalForm& f) {
  if (f.deflated) throw NumericalError("all_roots: the form is deflated (singular M)");
  const int n = f.modes(), J = static_cast<int>(f.poles.size()), dim = (2 + J) * n;
  // p z = v;  p M v = -K z - C v + sum Q_j y_j;  p y_j = z + lambda_j y_j.
  const Eigen::PartialPivLU<MatrixXd> lu(f.M);
  MatrixXd A = MatrixXd::Zero(dim, dim);
  A.block(0, n, n, n).setIdentity();
  A.block(n, 0, n, n) = -lu.solve(f.K);
  A.block(n, n, n, n) = -lu.solve(f.C);
  for (int j = 0; j < J; ++j) {
    A.block(n, (2 + j) * n, n, n) = lu.solve(f.Q[j]);
    A.block((2 + j) * n, 0, n, n).setIdentity();
    A.block((2 + j) * n, (2 + j) * n, n, n).diagonal().setConstant(f.poles[j]);
  }
  check_finite(A, 0.0);
  Eigen::EigenSolver<MatrixXd> es(A, true);
  check_eigenvalues(es, 0.0);
  RootSet out;
  out.notes = f.notes;
  for (int k = 0; k < dim; ++k) {
    const Complex p = es.eigenvalues()(k);
    if (p.imag() < 0) continue;
    const VectorXcd v = es.eigenvectors().col(k);
    if (v.head(n).norm() <= 1e-8 * v.norm()) continue;  // hidden at a pole
    Candidate c;
    c.p = p;
    c.z = unit(v.head(n));
    c.residual = rational_residual(f, p, c.z);
    add_candidate(out, std::move(c));
  }
  return out;
}

// ------------------------------------------------------------------ p = 0

namespace {

MatrixXd at_zero(const RationalForm& f) {
  // T(0) = K + sum Q_j / lambda_j (lambda_j != 0).
  MatrixXd T0 = f.K;
  for (std::size_t j = 0; j < f.poles.size(); ++j) T0 += f.Q[j] / f.poles[j];
  return T0;
}

}  // namespace

bool zero_crossing_sign(const RationalForm& form) {
  const Eigen::PartialPivLU<MatrixXd> lu(at_zero(form));
  double sign = lu.permutationP().determinant();
  const auto& u = lu.matrixLU();
  for (int i = 0; i < u.rows(); ++i) sign *= u(i, i) < 0 ? -1.0 : (u(i, i) > 0 ? 1.0 : 0.0);
  return sign < 0;
}

double scaled_zero_determinant(const RationalForm& form) {
  const MatrixXd T0 = at_zero(form);
  const Eigen::PartialPivLU<MatrixXd> lu(T0);
  double sign = lu.permutationP().determinant(), log_value = 0.0;
  const auto& u = lu.matrixLU();
  for (int i = 0; i < u.rows(); ++i) {
    if (u(i, i) == 0.0) return 0.0;
    sign *= u(i, i) < 0 ? -1.0 : 1.0;
    const double row = T0.row(i).norm();
    log_value += std::log(std::abs(u(i, i))) - std::log(row);
  }
  return sign * std::exp(log_value);
}

VectorXd zero_root_vector(const RationalForm& form) {
  const MatrixXd T0 = at_zero(form);
  const Eigen::FullPivLU<MatrixXd> lu(T0);
  VectorXd x = lu.solve(VectorXd::Ones(T0.rows()));
  if (!x.allFinite() || x.norm() == 0) {
    // Exactly singular: a kernel vector.
    const MatrixXd k = lu.kernel();
    x = k.col(0);
  }
  return x / x.norm();
}

}  // namespace ccflutter::stability
