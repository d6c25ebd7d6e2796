#include "ccflutter/structure/modes.hpp"

#include <cmath>

#include <Eigen/CholmodSupport>
#include <Spectra/SymGEigsShiftSolver.h>
#include <Spectra/MatOp/SparseSymMatProd.h>
#include <fmt/format.h>

#include "ccflutter/core/error.hpp"

namespace ccflutter::structure {

const char* to_string(ModeKind k) {
  switch (k) {
    case ModeKind::Bending: return "bending";
    case ModeKind::Torsion: return "torsion";
    case ModeKind::Rigid: return "rigid";
  }
  return "?";
}

namespace {

struct EigenPairs {
  Eigen::VectorXd values;   // omega^2, ascending
  Eigen::MatrixXd vectors;  // M-orthonormal columns
};

EigenPairs dense_solve(const StructuralModel& m, int count) {
  const Eigen::MatrixXd K = Eigen::MatrixXd(m.stiffness), M = Eigen::MatrixXd(m.mass);
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(K, M);
  if (es.info() != Eigen::Success) throw NumericalError("dense structural eigensolve failed");
  return {es.eigenvalues().head(count), es.eigenvectors().leftCols(count)};
}

/// y = (K - sigma M)^-1 x by a CHOLMOD factorisation (positive definite for sigma < 0).
class CholmodShiftInvert {
 public:
  using Scalar = double;
  CholmodShiftInvert(const Eigen::SparseMatrix<double>& K, const Eigen::SparseMatrix<double>& M)
      : K_(K), M_(M) {}
  Eigen::Index rows() const { return K_.rows(); }
  Eigen::Index cols() const { return K_.cols(); }
  void set_shift(double sigma) {
    Eigen::SparseMatrix<double> A = K_ - sigma * M_;
    solver_.compute(A);
    if (solver_.info() != Eigen::Success)
      throw NumericalError("CHOLMOD factorisation of K - sigma M failed");
  }
  void perform_op(const double* x, double* y) const {
    Eigen::Map<const Eigen::VectorXd> in(x, rows());
    Eigen::Map<Eigen::VectorXd> out(y, rows());
    out = solver_.solve(in);
  }

 private:
  const Eigen::SparseMatrix<double>& K_;
  const Eigen::SparseMatrix<double>& M_;
  Eigen::CholmodDecomposition<Eigen::SparseMatrix<double>, Eigen::Lower> solver_;
};

EigenPairs shift_invert_solve(const StructuralModel& m, int count) {
  // A negative shift keeps K - sigma M definite with rigid-body modes present; its size only
  // sets the conditioning (frequencies here are 1-1e4 rad/s).
  const double sigma = -1.0;
  CholmodShiftInvert op(m.stiffness, m.mass);
  Spectra::SparseSymMatProd<double> bop(m.mass);
  const int n = m.free_dofs();
  const int ncv = std::min(n, std::max(2 * count + 1, count + 20));
  Spectra::SymGEigsShiftSolver<CholmodShiftInvert, Spectra::SparseSymMatProd<double>,
                               Spectra::GEigsMode::ShiftInvert>
      solver(op, bop, count, ncv, sigma);
  solver.init();
  solver.compute(Spectra::SortRule::LargestMagn, 1000, 1e-12, Spectra::SortRule::SmallestAlge);
  if (solver.info() != Spectra::CompInfo::Successful)
    throw NumericalError("Spectra shift-invert structural eigensolve did not converge");
  return {solver.eigenvalues(), solver.eigenvectors()};
}

double m_dot(const Eigen::SparseMatrix<double>& M, const Eigen::VectorXd& a,
             const Eigen::VectorXd& b) {
  return a.dot(M * b);
}

/// Deterministic sign: the largest-magnitude entry positive.
void fix_sign(Eigen::Ref<Eigen::VectorXd> v) {
  Eigen::Index i;
  v.cwiseAbs().maxCoeff(&i);
  if (v(i) < 0) v = -v;
}

}  // namespace

Eigen::MatrixXd rigid_mode_shapes(const StructuralModel& m) {
  // Exact rigid modes: unit plunge, then pitch M-orthogonalised against it (plunge stays pure).
  Eigen::VectorXd pl = m.rigid_plunge, pt = m.rigid_pitch;
  pl /= std::sqrt(m_dot(m.mass, pl, pl));
  pt -= m_dot(m.mass, pl, pt) * pl;
  pt /= std::sqrt(m_dot(m.mass, pt, pt));
  Eigen::MatrixXd shapes(pl.size(), 2);
  shapes.col(0) = pl;
  shapes.col(1) = pt;
  return shapes;
}

ModalBasis compute_modes(const StructuralModel& m, int elastic_modes, EigenMethod method) {
  const int rigid = m.support == Support::Aircraft ? 2 : 0;
  const int n = m.free_dofs();
  if (elastic_modes < 1 || elastic_modes + rigid > n)
    throw Error(fmt::format("{} elastic modes requested but the model has only {} DOFs",
                            elastic_modes, n - rigid));
  const int count = elastic_modes + rigid;
  const bool dense = method == EigenMethod::Dense ||
                     (method == EigenMethod::Automatic && n <= kDenseEigenLimit);
  const EigenPairs pairs = dense ? dense_solve(m, count) : shift_invert_solve(m, count);

  ModalBasis basis;
  basis.rigid_modes = rigid;
  basis.shapes.resize(n, count);
  if (rigid) {
    basis.shapes.leftCols(2) = rigid_mode_shapes(m);
    basis.modes.push_back({"PL", ModeKind::Rigid, 0.0, 0.0});
    basis.modes.push_back({"PT", ModeKind::Rigid, 0.0, 0.0});
  }
  int bending = 0, torsion = 0;
  for (int j = 0; j < elastic_modes; ++j) {
    Eigen::VectorXd v = pairs.vectors.col(rigid + j);
    for (int r = 0; r < rigid; ++r) v -= m_dot(m.mass, basis.shapes.col(r), v) * basis.shapes.col(r);
    v /= std::sqrt(m_dot(m.mass, v, v));
    fix_sign(v);
    basis.shapes.col(rigid + j) = v;
    const double ub = v.dot(m.stiffness_bending * v), ut = v.dot(m.stiffness_torsion * v);
    const double fraction = ub / (ub + ut);
    const bool is_bending = fraction >= 0.5;
    const std::string label =
        is_bending ? fmt::format("{}B", ++bending) : fmt::format("{}T", ++torsion);
    // The Rayleigh quotient of the (mass-normalised) vector: the dense solver's eigenvalue is
    // accurate only to eps w_max^2 (4e-10 relative for the baseline's 1B), its vector to about
    // 1e-11, so the quotient gives w^2 to rounding (what finite differences of modes need).
    const double w2 = std::max(0.0, v.dot(m.stiffness * v));
    basis.modes.push_back(
        {label, is_bending ? ModeKind::Bending : ModeKind::Torsion, std::sqrt(w2), fraction});
  }
  basis.shapes_full = m.to_full * basis.shapes;
  return basis;
}

}  // namespace ccflutter::structure
