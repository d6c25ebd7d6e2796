#include "ccflutter/stability/aeroelastic_system.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "ccflutter/aero/tail.hpp"
#include "ccflutter/core/error.hpp"

namespace ccflutter::stability {

using aero::AeroModel;
using structure::Support;

namespace {

/// The rows of r = [w, w', phi] the strip loads do virtual work on (L dw + M_ea dphi, paper
/// Eq. 10): the rows of work_selection() that are not zero.
constexpr int kWorkRows = 2;
constexpr int kWorkRow[kWorkRows] = {0, 2};

}  // namespace

AeroelasticModel::AeroelasticModel(CaseDefinition definition,
                                   std::shared_ptr<const StructuralCase> structure)
    : definition_(std::move(definition)), structure_(std::move(structure)) {
  const auto& phi = structure_->basis.shapes_full;
  for (const auto& s : structure_->model.strips) {
    Eigen::MatrixXd local(s.dofs.size(), phi.cols());
    for (int i = 0; i < s.dofs.size(); ++i) local.row(i) = phi.row(s.dofs(i));
    strips_.push_back({s.element, s.station, s.weight, s.shape * local});
  }
  if (structure_->model.support == Support::Aircraft)
    rigid_rows_ = structure_->basis.shapes.topRows(2);  // free DOFs 0, 1 are w0, theta0
  // Gamma_ab = sum_e l_e S_e(a,:)^T S_e(b,:): the strip integrals of the modal kinematics, so that
  // strips with equal aerodynamics assemble in O(1) per airspeed, whatever the mesh. Only the rows
  // a of the virtual work (w and phi: the loads do no work on w') are ever weighted.
  const int n = modes();
  gamma_ = Eigen::MatrixXd::Zero(n * n, 3 * kWorkRows);
  for (int ia = 0; ia < kWorkRows; ++ia)
    for (int b = 0; b < 3; ++b) {
      Eigen::Map<Eigen::MatrixXd> g(gamma_.col(3 * ia + b).data(), n, n);
      const int a = kWorkRow[ia];
      for (const auto& st : strips_) g.noalias() += st.weight * st.shape.row(a).transpose() * st.shape.row(b);
    }
}

Eigen::VectorXd AeroelasticModel::natural_frequencies() const {
  Eigen::VectorXd w(modes());
  for (int i = 0; i < modes(); ++i) w(i) = structure_->basis.modes[i].frequency;
  return w;
}

namespace {

// Virtual work of [L, M_ea] on r = [w, w', phi]: L dw + M_ea dphi (paper Eq. 10, MODEL §2).
Eigen::Matrix<double, 3, 2> work_selection() {
  Eigen::Matrix<double, 3, 2> s = Eigen::Matrix<double, 3, 2>::Zero();
  s(0, 0) = 1.0;
  s(2, 1) = 1.0;
  return s;
}

}  // namespace

namespace {

/// C_mu of a strip: the number, or its Dual carrying the airspeed's and the blowing level's rates.
double strip_cmu(const aero::Blowing& b, double mach, int element, int elements, double) {
  return aero::blowing_cmu(b, mach, element, elements);
}
Dual strip_cmu(const aero::Blowing& b, Dual mach, int element, int elements, double level_rate) {
  return aero::blowing_cmu(b, mach, element, elements, level_rate);
}

/// A double matrix as one of scalar S (constants: zero derivative).
template <class S>
auto as(const Eigen::MatrixXd& m) {
  return m.template cast<S>();
}

/// G P for the double strip integrals G: one product; for Dual coefficients P, two double
/// products (values and derivatives: G is constant) instead of a product of Dual matrices.
Eigen::MatrixXd integrate(const Eigen::MatrixXd& G, const Eigen::MatrixXd& P) { return G * P; }

Eigen::Matrix<Dual, Eigen::Dynamic, Eigen::Dynamic> integrate(
    const Eigen::MatrixXd& G, const Eigen::Matrix<Dual, Eigen::Dynamic, Eigen::Dynamic>& P) {
  const Eigen::Index m = P.cols();
  Eigen::MatrixXd both(P.rows(), 2 * m);
  both.leftCols(m) = values(P);
  both.rightCols(m) = derivatives(P);
  const Eigen::MatrixXd r = G * both;  // one product for values and derivatives
  Eigen::Matrix<Dual, Eigen::Dynamic, Eigen::Dynamic> out(r.rows(), m);
  for (Eigen::Index j = 0; j < m; ++j)
    for (Eigen::Index i = 0; i < r.rows(); ++i) out(i, j) = Dual(r(i, j), r(i, m + j));
  return out;
}

}  // namespace

template <class S>
bool AeroelasticModel::shares_poles(const std::vector<aero::StripAeroT<S>>& strips) {
  const auto diagonal_values = [](const aero::StripAeroT<S>& a) {
    return Eigen::MatrixXd(values(a.A));
  };
  const Eigen::MatrixXd a0 = diagonal_values(strips.front());
  for (const auto& a : strips) {
    const Eigen::MatrixXd ai = diagonal_values(a);
    if (ai.rows() != a0.rows() || !ai.isDiagonal(0.0) || ai.diagonal() != a0.diagonal())
      return false;
  }
  return true;
}

template <class S>
void AeroelasticModel::add_direct_terms(const ModalStrip& st, const aero::StripAeroT<S>& a,
                                        ModalSystemT<S>& s) {
  using Matrix = typename ModalSystemT<S>::Matrix;
  const Eigen::MatrixXd work = st.weight * st.shape.transpose() * work_selection();  // n x 2
  const Matrix w = as<S>(work), shape = as<S>(st.shape);
  s.K.noalias() -= w * a.Dr * shape;  // aerodynamic stiffness Ka moves to the left
  s.C.noalias() -= w * a.Dv * shape;  // aerodynamic damping Ca
  s.M.noalias() -= w * a.Da * shape;  // apparent mass
}

template <class S>
void AeroelasticModel::stack_states(const std::vector<aero::StripAeroT<S>>& strips,
                                    ModalSystemT<S>& s) const {
  using Matrix = typename ModalSystemT<S>::Matrix;
  const int n = modes();
  int states = 0;
  for (const auto& a : strips) states += static_cast<int>(a.A.rows());
  s.F = Matrix::Zero(n, states);
  s.A = Matrix::Zero(states, states);
  s.G1 = Matrix::Zero(states, n);
  s.G2 = Matrix::Zero(states, n);
  int offset = 0;
  for (std::size_t e = 0; e < strips_.size(); ++e) {
    const auto& st = strips_[e];
    const auto& a = strips[e];
    add_direct_terms(st, a, s);
    const int k = static_cast<int>(a.A.rows());
    if (k > 0) {
      const Matrix shape = as<S>(st.shape);
      const Eigen::MatrixXd work = st.weight * st.shape.transpose() * work_selection();
      s.F.middleCols(offset, k) = as<S>(work) * a.C;
      s.A.block(offset, offset, k, k) = a.A;
      s.G1.middleRows(offset, k) = a.Br * shape;
      s.G2.middleRows(offset, k) = a.Bv * shape;
    }
    offset += k;
  }
}

// With every strip's state matrix the same diagonal diag(lambda_j), the modal force of pole j,
// xi_j = sum_e F_e[:, j] x_ej, obeys xi_j' = lambda_j xi_j + R1_j z + R2_j z' with
// R_j = sum_e F_e[:, j] G_e[j, :]: n states per pole carry the whole transfer function exactly
// (the other strip states are hidden modes at lambda_j that no force sees).
template <class S>
void AeroelasticModel::aggregate_states(const std::vector<aero::StripAeroT<S>>& strips,
                                        ModalSystemT<S>& s) const {
  using Matrix = typename ModalSystemT<S>::Matrix;
  const int n = modes();
  const int poles = static_cast<int>(strips.front().A.rows());
  s.F = Matrix::Zero(n, poles * n);
  s.A = Matrix::Zero(poles * n, poles * n);
  s.G1 = Matrix::Zero(poles * n, n);
  s.G2 = Matrix::Zero(poles * n, n);
  s.block_poles.resize(poles);
  for (int j = 0; j < poles; ++j) {
    s.F.middleCols(j * n, n).setIdentity();
    s.A.block(j * n, j * n, n, n).diagonal().setConstant(strips.front().A(j, j));
    s.block_poles[j] = strips.front().A(j, j);
  }
  for (std::size_t e = 0; e < strips_.size(); ++e) {
    const auto& st = strips_[e];
    const auto& a = strips[e];
    add_direct_terms(st, a, s);
    const Matrix shape = as<S>(st.shape);
    const Eigen::MatrixXd work = st.weight * st.shape.transpose() * work_selection();
    const Matrix force = as<S>(work) * a.C;                   // n x poles
    const Matrix g1 = a.Br * shape, g2 = a.Bv * shape;       // poles x n
    for (int j = 0; j < poles; ++j) {
      s.G1.middleRows(j * n, n).noalias() += force.col(j) * g1.row(j);
      s.G2.middleRows(j * n, n).noalias() += force.col(j) * g2.row(j);
    }
  }
}

// Every strip with the same aerodynamics (the same section model per unit length): the strip sums
// of Eq. 14-15 become sum_ab P(a,b) Gamma_ab with 3 x 3 coefficient matrices P (one column of
// coefficients per matrix wanted, all in one product with the stacked Gamma), and the aggregated
// states of aggregate_states() follow the same way.
template <class S>
void AeroelasticModel::assemble_uniform(const aero::StripAeroT<S>& a, ModalSystemT<S>& s,
                                        bool state_blocks) const {
  using Matrix = typename ModalSystemT<S>::Matrix;
  const int n = modes();
  const int poles = static_cast<int>(a.A.rows());
  const Eigen::Matrix<S, 3, 2> sel = work_selection().cast<S>();
  // Coefficients: Ka, Ca, apparent mass, then per pole the inputs from z and from z'; of each 3 x 3
  // coefficient matrix the rows of the virtual work (the w' row of sel is zero).
  Matrix P(3 * kWorkRows, 3 + 2 * poles);
  const auto put = [&](int column, const Eigen::Matrix<S, 3, 3>& m) {
    for (int ia = 0; ia < kWorkRows; ++ia)
      for (int k = 0; k < 3; ++k) P(3 * ia + k, column) = m(kWorkRow[ia], k);
  };
  put(0, sel * a.Dr);
  put(1, sel * a.Dv);
  put(2, sel * a.Da);
  for (int j = 0; j < poles; ++j) {
    const Eigen::Matrix<S, 3, 1> force = sel * a.C.col(j);
    put(3 + j, force * a.Br.row(j));
    put(3 + poles + j, force * a.Bv.row(j));
  }
  const Matrix integrals = integrate(gamma_, P);  // n^2 x (3 + 2 poles)
  const auto matrix = [&](int column) { return Eigen::Map<const Matrix>(integrals.col(column).data(), n, n); };
  s.K -= matrix(0);
  s.C -= matrix(1);
  s.M -= matrix(2);
  s.G1.resize(poles * n, n);
  s.G2.resize(poles * n, n);
  s.block_poles.resize(poles);
  for (int j = 0; j < poles; ++j) {
    s.block_poles[j] = a.A(j, j);
    s.G1.middleRows(j * n, n) = matrix(3 + j);
    s.G2.middleRows(j * n, n) = matrix(3 + poles + j);
  }
  if (!state_blocks) return;
  s.F = Matrix::Zero(n, poles * n);
  s.A = Matrix::Zero(poles * n, poles * n);
  for (int j = 0; j < poles; ++j) {
    s.F.middleCols(j * n, n).setIdentity();
    s.A.block(j * n, j * n, n, n).diagonal().setConstant(a.A(j, j));
  }
}

bool AeroelasticModel::uniform_span() const {
  const auto& f = definition_.blowing.spanwise_factor;
  return definition_.support == Support::Section ||
         std::all_of(f.begin(), f.end(), [&](double x) { return x == f.front(); });
}

ModalSystem AeroelasticModel::modal_system(double velocity, double density_factor, bool state_blocks) const {
  return build<double>(velocity, density_factor, 0.0, state_blocks);
}

ModalSystemT<Dual> AeroelasticModel::modal_system_derivative(double velocity, double density_factor,
                                                             FlightRate rate, bool state_blocks) const {
  return build<Dual>(Dual(velocity, rate.velocity), Dual(density_factor, rate.density_factor),
                     rate.blowing_level, state_blocks);
}

template <class S>
ModalSystemT<S> AeroelasticModel::build(S velocity, S density_factor, double blowing_level_rate,
                                        bool state_blocks) const {
  using Matrix = typename ModalSystemT<S>::Matrix;
  const CaseDefinition& c = definition_;
  const int n = modes();
  const bool section = c.support == Support::Section;
  const double sweep = section ? 0.0 : c.wing.sweep;
  const S rho = c.flight.density * density_factor;
  const S vn = velocity * std::cos(sweep);
  const S mach = vn / c.flight.speed_of_sound;
  const aero::StripGeometry geometry{c.wing.chord, c.wing.elastic_axis, sweep};
  const aero::SectionFlowT<S> flow{vn, mach, c.wing.chord, rho};

  ModalSystemT<S> s;
  s.notes.mach = value(mach);
  AeroModel model = c.aero.model;
  if (model == AeroModel::Leishman && value(mach) < aero::kLeishmanMinMach) {
    if (c.aero.low_mach == LowMachPolicy::Error)
      throw Error(fmt::format(
          "normal Mach {:.4f} at V = {} is below {}, the lower limit of the compressible "
          "(Leishman) model; start the sweep at V >= {:.4g} or set aero.low_mach: incompressible",
          value(mach), value(velocity), aero::kLeishmanMinMach,
          aero::kLeishmanMinMach * c.flight.speed_of_sound / std::cos(sweep)));
    model = AeroModel::Wagner;
    s.notes.incompressible = true;
  }

  // Structure: mass-normalised modes, K = diag(w^2), optional modal structural damping.
  const Eigen::VectorXd w = natural_frequencies();
  s.M = Matrix::Identity(n, n);
  s.K = as<S>(Eigen::MatrixXd(w.array().square().matrix().asDiagonal()));
  s.C = Matrix::Zero(n, n);
  if (c.damping_model == StructuralDampingModel::Modal)
    s.C.diagonal() = (2.0 * c.structural_damping * w).template cast<S>();

  const int elements = section ? 1 : c.wing.elements;
  // Reduced solver with the same aerodynamics on every strip: one section model, O(1) assembly.
  const bool one_model = c.solver == SolverKind::Reduced && uniform_span();
  std::vector<aero::StripAeroT<S>> strip_models;
  strip_models.reserve(one_model ? 1 : strips_.size());
  bool first = true;
  for (const auto& st : strips_) {
    if (one_model && !first) break;
    const S cmu = section ? S(0.0) : strip_cmu(c.blowing, mach, st.element, elements, blowing_level_rate);
    const aero::AirfoilPointT<S> point = c.airfoil.at(mach, cmu, c.flight.alpha_deg);
    aero::SectionAirfoilT<S> airfoil{point.lift_slope, point.moment_slope, point.lift_slope};
    if (c.aero.pitch_rate_moment == PitchRateMoment::Unblown)
      airfoil.pitch_rate_lift_slope = c.airfoil.at(mach, S(0.0), c.flight.alpha_deg).lift_slope;
    const double cmu_v = value(cmu), lift_v = value(point.lift_slope);
    s.notes.clamped = s.notes.clamped || point.clamped;
    s.notes.cmu_min = first ? cmu_v : std::min(s.notes.cmu_min, cmu_v);
    s.notes.cmu_max = first ? cmu_v : std::max(s.notes.cmu_max, cmu_v);
    s.notes.lift_slope_min = first ? lift_v : std::min(s.notes.lift_slope_min, lift_v);
    s.notes.lift_slope_max = first ? lift_v : std::max(s.notes.lift_slope_max, lift_v);
    first = false;
    strip_models.push_back(aero::strip_aero(model, airfoil, flow, geometry, c.aero.coefficients));
  }

  if (one_model && Eigen::MatrixXd(values(strip_models.front().A)).isDiagonal(0.0)) {
    assemble_uniform(strip_models.front(), s, state_blocks);
  } else {
    if (one_model) {  // (not reached with the models of aero/: their A is diagonal)
      strip_models.assign(strips_.size(), strip_models.front());
    }
    const bool shared = shares_poles(strip_models);
    if (c.solver == SolverKind::Reduced && !shared) s.notes.full_fallback = true;
    if (c.solver == SolverKind::Reduced && shared) aggregate_states(strip_models, s);
    else stack_states(strip_models, s);
  }

  if (c.tail && c.support == Support::Aircraft) {
    const aero::TailLoadsT<S> t = aero::tail_loads(*c.tail, velocity, rho);
    const Matrix rows = as<S>(rigid_rows_);
    s.K.noalias() -= rows.transpose() * t.stiffness * rows;
    s.C.noalias() -= rows.transpose() * t.damping * rows;
  }
  return s;
}

Eigen::MatrixXd AeroelasticModel::state_matrix(const ModalSystem& s) {
  if (!s.block_poles.empty() && s.A.rows() == 0)
    throw std::logic_error("state_matrix: the modal system was built without its state blocks");
  const int n = s.modes(), m = s.states();
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2 * n + m, 2 * n + m);
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(s.M);
  A.block(0, n, n, n).setIdentity();
  A.block(n, 0, n, n) = -lu.solve(s.K);
  A.block(n, n, n, n) = -lu.solve(s.C);
  if (m > 0) {
    A.block(n, 2 * n, n, m) = lu.solve(s.F);
    A.block(2 * n, 0, m, n) = s.G1;
    A.block(2 * n, n, m, n) = s.G2;
    A.block(2 * n, 2 * n, m, m) = s.A;
  }
  return A;
}

}  // namespace ccflutter::stability
