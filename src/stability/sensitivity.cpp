#include "ccflutter/stability/sensitivity.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

#include <Eigen/SparseLU>
#include <fmt/format.h>

#include "ccflutter/aero/blowing.hpp"
#include "ccflutter/aero/section_model.hpp"
#include "ccflutter/core/error.hpp"
#include "ccflutter/stability/tracking.hpp"
#include "ccflutter/structure/modes.hpp"

namespace ccflutter::stability {

using Cplx = std::complex<double>;
using Eigen::MatrixXcd;
using Eigen::MatrixXd;
using Eigen::VectorXcd;
using Eigen::VectorXd;

// ------------------------------------------------------------------ roots and their derivatives

MatrixXcd form_at(const RationalForm& form, Cplx p) {
  MatrixXcd T;
  form.evaluate(p, T);
  return T;
}

RootPoint solve_root(const RationalForm& form, Cplx guess, const VectorXcd& z0, double scale) {
  RootPoint r;
  NewtonOptions options;
  options.scale = scale;
  options.max_iterations = 20;
  const VectorXcd start = z0.size() == form.modes() ? z0 : VectorXcd::Ones(form.modes()).eval();
  const NewtonRoot root = newton_root(form, guess, start, options);
  r.p = root.p;
  r.z = root.z;
  MatrixXcd T, dT;
  form.evaluate(r.p, T, dT);
  const double dt_norm = std::max(dT.norm(), std::numeric_limits<double>::min());
  if (root.converged()) {
    r.converged = true;
    r.y = root.y;
    // y^H T_p z = 1 with z of unit norm: |y| ||T_p|| is about 1 for a well separated simple
    // root and unbounded as two roots coalesce (the left and right vectors turn orthogonal
    // through T_p).
    r.separation = 1.0 / (r.y.norm() * dt_norm);
    return r;
  }
  // Newton converges only linearly to a defective double root and stops: a repeated root when
  // T is nearly singular there with its singular vectors orthogonal through T_p.
  if (!std::isfinite(std::abs(r.p))) return r;
  const Eigen::JacobiSVD<MatrixXcd> svd(T, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const int n = form.modes();
  const auto& sigma = svd.singularValues();
  const Cplx ytz = svd.matrixU().col(n - 1).dot(dT * svd.matrixV().col(n - 1));
  r.repeated = sigma(n - 1) <= 1e-6 * sigma(0) && std::abs(ytz) / dt_norm < 1e-3;
  return r;
}

Cplx eigenvalue_derivative(const RootPoint& r, const MatrixXcd& D) { return -r.y.dot(D * r.z); }

double damping_derivative(Cplx p, Cplx dp) {
  const double a = std::abs(p);
  if (a == 0) return std::nan("");
  return -dp.real() / a + p.real() * (std::conj(p) * dp).real() / (a * a * a);
}

// ------------------------------------------------------------------ smooth pieces of the aero data

// File-local names live in a named namespace: the unity build joins this file with others.
namespace sensitivity_detail {

long cell(const std::vector<double>& grid, double x) {
  return static_cast<long>(std::upper_bound(grid.begin(), grid.end(), x) - grid.begin());
}

/// Every airfoil-table lookup of the case at airspeed v: its coordinate (the normal Mach number,
/// then C_mu of each strip) and the grid it is interpolated on; and whether the compressible
/// model hands over to the incompressible one there.
struct Lookups {
  bool low_mach = false;
  std::vector<double> values;
  std::vector<const std::vector<double>*> grids;
};

/// The normal Mach number of the strips at airspeed v (as the model's build).
double normal_mach(const CaseDefinition& c, double v) {
  const bool section = c.support == structure::Support::Section;
  return v * std::cos(section ? 0.0 : c.wing.sweep) / c.flight.speed_of_sound;
}

/// Lookup `index` of lookups() at airspeed v: 0 the normal Mach number, i > 0 C_mu of strip i - 1.
double lookup_value(const CaseDefinition& c, double v, int index) {
  const double mach = normal_mach(c, v);
  return index == 0 ? mach : aero::blowing_cmu(c.blowing, mach, index - 1, c.wing.elements);
}

Lookups lookups(const CaseDefinition& c, double v) {
  Lookups l;
  const bool section = c.support == structure::Support::Section;
  const double mach = normal_mach(c, v);
  l.low_mach = c.aero.model == aero::AeroModel::Leishman && mach < aero::kLeishmanMinMach;
  if (!c.airfoil.table) return l;
  const auto& t = *c.airfoil.table;
  l.values.push_back(mach);
  l.grids.push_back(&t.mach);
  if (section) return l;
  const auto& f = c.blowing.spanwise_factor;
  const bool uniform = std::all_of(f.begin(), f.end(), [&](double x) { return x == f.front(); });
  const int strips = uniform ? 1 : c.wing.elements;
  for (int e = 0; e < strips; ++e) {
    l.values.push_back(lookup_value(c, v, e + 1));
    l.grids.push_back(&t.cmu);
  }
  return l;
}

/// The grid cells of every lookup at airspeed v, and the model in use.
std::vector<long> piece_signature(const CaseDefinition& c, double v) {
  const Lookups l = lookups(c, v);
  std::vector<long> s{l.low_mach};
  for (std::size_t i = 0; i < l.values.size(); ++i) s.push_back(cell(*l.grids[i], l.values[i]));
  return s;
}

/// One grid line of the airfoil data: lookup `index` at grid value `value`.
struct GridLine {
  int index = -1;
  double value = 0.0;
};

/// The single grid line crossed between airspeeds a and b (index -1 when none, several, or the
/// change of aerodynamic model).
GridLine grid_line_between(const CaseDefinition& c, double a, double b) {
  const Lookups la = lookups(c, a), lb = lookups(c, b);
  GridLine line;
  if (la.low_mach != lb.low_mach) return line;
  for (std::size_t i = 0; i < la.values.size(); ++i) {
    const long ca = cell(*la.grids[i], la.values[i]), cb = cell(*lb.grids[i], lb.values[i]);
    if (ca == cb) continue;
    if (line.index >= 0 || std::abs(ca - cb) != 1) return GridLine{};
    line.index = static_cast<int>(i);
    line.value = (*la.grids[i])[static_cast<std::size_t>(std::min(ca, cb))];
  }
  return line;
}

/// The airspeed in [a, b] where lookup `line` of `c` meets its grid value (bisection to
/// rounding: lookups are monotone in airspeed); NaN when [a, b] does not bracket it.
double on_grid_line(const CaseDefinition& c, const GridLine& line, double a, double b) {
  const auto f = [&](double v) { return lookup_value(c, v, line.index) - line.value; };
  double fa = f(a);
  if ((fa < 0) == (f(b) < 0)) return std::nan("");
  for (int it = 0; it < 200 && b - a > 1e-15 * std::abs(b); ++it) {
    const double m = 0.5 * (a + b), fm = f(m);
    if ((fm < 0) == (fa < 0)) {
      a = m;
      fa = fm;
    } else {
      b = m;
    }
  }
  return 0.5 * (a + b);
}

}  // namespace sensitivity_detail

using sensitivity_detail::piece_signature;

std::vector<long> aero_piece(const CaseDefinition& c, double v) { return piece_signature(c, v); }

bool same_aero_piece(const CaseDefinition& c, double v1, double v2) {
  return piece_signature(c, v1) == piece_signature(c, v2);
}

double smooth_half_width(const CaseDefinition& c, double v, double wanted) {
  const auto here = piece_signature(c, v);
  for (double d = wanted; d >= 1e-9 * v; d *= 0.5)
    if (piece_signature(c, v - d) == here && piece_signature(c, v + d) == here) return d;
  return 0.0;
}

// ------------------------------------------------------------------ modes moved with the parameter

namespace sensitivity_detail {

/// Nelson's bordered systems of a structure's elastic modes: for mode i with (K - l M) phi = 0,
/// phi^T M phi = 1, the change of the mode along a parameter solves
///   [K - l M, -M phi; -phi^T M, 0] [phi'; l'] = [-(K' - l M') phi; phi^T M' phi / 2].
/// The matrix depends on the structure only: factorized once per mode (on first use) and shared
/// by every parameter of the case.
class NelsonModes {
 public:
  explicit NelsonModes(const StructuralCase& base) : base_(base), lu_(base.basis.shapes.cols()) {}

  /// [phi'; l'] of elastic mode i for dK phi, dM phi (K' phi_i and M' phi_i); throws
  /// NumericalError where the system is singular.
  VectorXd solve(int i, const VectorXd& dK_phi, const VectorXd& dM_phi, const std::string& key) {
    const VectorXd phi = base_.basis.shapes.col(i);
    const double lambda = phi.dot(base_.model.stiffness * phi);
    auto& lu = lu_[static_cast<std::size_t>(i)];
    if (!lu) factorize(i, phi, lambda);
    if (lu->info() != Eigen::Success)
      throw NumericalError(fmt::format("mode {} is repeated: no derivative of the modes in {}",
                                       base_.basis.modes[i].label, key));
    const int dofs = base_.model.free_dofs();
    VectorXd rhs(dofs + 1);
    rhs.head(dofs) = -(dK_phi - lambda * dM_phi);
    rhs(dofs) = 0.5 * phi.dot(dM_phi);
    return lu->solve(rhs);
  }

 private:
  using LU = Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>>;
  void factorize(int i, const VectorXd& phi, double lambda) {
    const auto& K = base_.model.stiffness;
    const auto& M = base_.model.mass;
    const int dofs = base_.model.free_dofs();
    const VectorXd m_phi = M * phi;
    std::vector<Eigen::Triplet<double>> entries;
    const Eigen::SparseMatrix<double> shifted = K - lambda * M;
    entries.reserve(static_cast<std::size_t>(shifted.nonZeros() + 2 * dofs));
    for (int col = 0; col < shifted.outerSize(); ++col)
      for (Eigen::SparseMatrix<double>::InnerIterator it(shifted, col); it; ++it)
        entries.emplace_back(static_cast<int>(it.row()), static_cast<int>(it.col()), it.value());
    for (int j = 0; j < dofs; ++j)
      if (m_phi(j) != 0.0) {
        entries.emplace_back(j, dofs, -m_phi(j));
        entries.emplace_back(dofs, j, -m_phi(j));
      }
    Eigen::SparseMatrix<double> bordered(dofs + 1, dofs + 1);
    bordered.setFromTriplets(entries.begin(), entries.end());
    auto& lu = lu_[static_cast<std::size_t>(i)];
    lu = std::make_unique<LU>();
    lu->analyzePattern(bordered);
    lu->factorize(bordered);
  }

  const StructuralCase& base_;
  std::vector<std::unique_ptr<LU>> lu_;
};

using SparseMatrix = Eigen::SparseMatrix<double>;

/// K' and M' of a parameter that changes the structure: the stencil's sum of assembled matrices,
/// taken before the product with the modes. (The sum of the products K_k Phi, each a smooth mode
/// times a stiffness with ~1e4-fold cancellation, lost 1e4 eps / h of K' Phi: 2e-4 of the SP
/// divergence recovery's derivative to EI, whose bilinear form is 7.5e-6 of the matrices' size.)
std::pair<SparseMatrix, SparseMatrix> structure_derivative(const SensitivityParameter& parameter,
                                                           const std::vector<structure::StructuralModel>& models) {
  const auto& stencil = parameter.stencil;
  SparseMatrix dK = stencil[0].weight * models[0].stiffness, dM = stencil[0].weight * models[0].mass;
  for (std::size_t k = 1; k < stencil.size(); ++k) {
    dK += stencil[k].weight * models[k].stiffness;
    dM += stencil[k].weight * models[k].mass;
  }
  return {dK, dM};
}

std::vector<std::shared_ptr<const StructuralCase>> moved_structures(
    const CaseDefinition& definition, const std::shared_ptr<const StructuralCase>& base,
    const SensitivityParameter& parameter, NelsonModes& nelson) {
  const auto& stencil = parameter.stencil;
  std::vector<std::shared_ptr<const StructuralCase>> out(stencil.size());
  const std::string key = structural_key(definition);
  std::vector<bool> moved(stencil.size(), false);
  for (std::size_t k = 0; k < stencil.size(); ++k)
    moved[k] = stencil[k].definition && structural_key(*stencil[k].definition) != key;
  if (std::none_of(moved.begin(), moved.end(), [](bool b) { return b; })) return out;

  std::vector<structure::StructuralModel> models;
  models.reserve(stencil.size());
  for (std::size_t k = 0; k < stencil.size(); ++k)
    models.push_back(moved[k] ? build_structural_model(*stencil[k].definition) : base->model);
  const int dofs = base->model.free_dofs();
  for (const auto& m : models)
    if (m.free_dofs() != dofs || m.full_dofs != base->model.full_dofs)
      throw Error(fmt::format("{} changes the number of structural DOFs", parameter.key));

  // dK/dtheta Phi, dM/dtheta Phi: all Nelson's systems need of K' and M'.
  const auto& basis = base->basis;
  const int n = static_cast<int>(basis.shapes.cols()), rigid = basis.rigid_modes;
  const auto [dK, dM] = structure_derivative(parameter, models);
  const MatrixXd dK_phi = dK * basis.shapes, dM_phi = dM * basis.shapes;
  MatrixXd dshapes = MatrixXd::Zero(dofs, n);
  VectorXd dlambda = VectorXd::Zero(n);
  for (int i = rigid; i < n; ++i) {
    const VectorXd solution = nelson.solve(i, dK_phi.col(i), dM_phi.col(i), parameter.key);
    dshapes.col(i) = solution.head(dofs);
    dlambda(i) = solution(dofs);
  }

  for (std::size_t k = 0; k < stencil.size(); ++k) {
    if (!moved[k]) continue;
    const double s = stencil[k].offset;
    auto c = std::make_shared<StructuralCase>();
    c->model = std::move(models[k]);
    c->basis = basis;
    c->basis.shapes = basis.shapes + s * dshapes;
    if (rigid > 0) c->basis.shapes.leftCols(rigid) = structure::rigid_mode_shapes(c->model);
    for (int i = rigid; i < n; ++i) {
      const double w = basis.modes[i].frequency;
      c->basis.modes[i].frequency = std::sqrt(std::max(0.0, w * w + s * dlambda(i)));
    }
    c->basis.shapes_full = c->model.to_full * c->basis.shapes;
    out[k] = std::move(c);
  }
  return out;
}

}  // namespace sensitivity_detail

std::vector<std::shared_ptr<const StructuralCase>> stencil_structures(
    const CaseDefinition& definition, const std::shared_ptr<const StructuralCase>& base,
    const SensitivityParameter& parameter) {
  sensitivity_detail::NelsonModes nelson(*base);
  return sensitivity_detail::moved_structures(definition, base, parameter, nelson);
}

// ------------------------------------------------------------------ the events

namespace sensitivity_detail {

// Row statuses (SENSITIVITIES.md).
constexpr const char* kOk = "ok";
constexpr const char* kSweepEnd = "sweep_end";          // fixed at an end of the sweep: 0
constexpr const char* kRealRoot = "real_root";          // zeta = +-1 on a real root: 0
constexpr const char* kRepeated = "repeated_root";      // coalescing roots: undefined
constexpr const char* kTangency = "tangency";           // the event touches, not crosses
constexpr const char* kGridLine = "table_grid_line";    // on an edge of the airfoil data
constexpr const char* kNotLocated = "not_located";      // the event could not be refined
constexpr const char* kFailed = "failed";               // the system could not be evaluated
constexpr const char* kIllConditioned = "ill_conditioned";  // rounding leaves < 5 digits

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
/// Relative airspeed steps: T_V at fixed p (assembly, exact to rounding), and the stencil of
/// the second derivatives at a minimum (roots, exact to rounding).
constexpr double kTransferStep = 1e-4;
/// A crossing's root must meet its condition to this (damping ratio; least singular value of
/// T~(0) relative to the largest): the analysis refined it to 1e-10 in airspeed.
constexpr double kCrossingCheck = 1e-6;
/// |zeta_V| V below this: the root touches the threshold (tangency), no crossing derivative.
constexpr double kTangencySlope = 1e-8;
constexpr double kMinimumStep = 1e-4;
/// Relative airspeed step of T_VV, the central difference of the exact T_V at a minimum
/// (Richardson: truncation (step)^4, rounding eps / step; the smooth piece may allow less). Small
/// enough that the plain central difference, the check of the Richardson value, has a truncation
/// (step^2 / 6 of the airspeed scale of T_VV) far below kLocationAgreement.
constexpr double kCurvatureStep = 1e-4;
/// A location derivative is printed only when the locations from the Richardson T_VV and from the
/// plain central T_VV agree to this, relative (or to 1e-9 of |V* / theta|, a normalised 1e-9, for
/// a derivative that is nearly 0). For the blowing level the check's location also takes the plain
/// central T_Vtheta (an airspeed difference of the exact T_theta, like T_VV); for other parameters
/// zeta_Vtheta is shared by both (the stencil of exact T_V) and is checked against whole analyses
/// by the tests ([whole]), not at run time.
constexpr double kLocationAgreement = 1e-5;

/// Newton in V has converged: the step is at rounding level, or below 1e-8 v and no longer
/// shrinking (the noise floor of the derivatives; the event is then known to 1e-8 relative, which
/// moves no derivative beyond rounding).
bool converged(double dv, double v, double last) {
  const double a = std::abs(dv);
  return a <= 1e-13 * v || (a <= 1e-8 * v && std::isfinite(last) && a >= 0.5 * last);
}

/// One parameter: the models at its stencil points (null: the case's own model).
struct Stencil {
  const SensitivityParameter* parameter;
  std::vector<std::unique_ptr<AeroelasticModel>> own;
  std::vector<const AeroelasticModel*> models;
  std::vector<std::optional<NeutralSubspace>> neutral;
  double zeta_s_slope = 0.0;  ///< d zeta_s / d theta
  std::string error;          ///< why the stencil could not be built
};

/// A root at one airspeed with its airspeed derivative.
struct Local {
  RootPoint root;
  double v = 0.0;
  double zeta = 0.0;
  Cplx dpdv;
  double zeta_v = 0.0;
  bool on_edge = false;
};

class Engine {
 public:
  explicit Engine(const SensitivityInputs& in)
      : in_(in), def_(in.model.definition()), neutral_(neutral_subspace(in.model)), nelson_(*in.structure) {
    for (const auto& p : def_.sensitivities) stencils_.push_back(make_stencil(p));
  }

  std::vector<Sensitivity> run() {
    for (const auto& c : in_.crossings) crossing(c);
    for (const auto& m : in_.min_damping) minimum(m);
    return std::move(rows_);
  }

 private:
  Stencil make_stencil(const SensitivityParameter& p) {
    Stencil s;
    s.parameter = &p;
    try {
      const auto structures = moved_structures(def_, in_.structure, p, nelson_);
      for (std::size_t k = 0; k < p.stencil.size(); ++k) {
        const auto& pt = p.stencil[k];
        const CaseDefinition& d = pt.definition ? *pt.definition : def_;
        s.zeta_s_slope += pt.weight * d.structural_damping;
        if (!pt.definition) {
          s.own.push_back(nullptr);
          s.models.push_back(&in_.model);
          s.neutral.push_back(neutral_);
          continue;
        }
        s.own.push_back(std::make_unique<AeroelasticModel>(
            d, structures[k] ? structures[k] : in_.structure));
        s.models.push_back(s.own.back().get());
        s.neutral.push_back(neutral_subspace(*s.models.back()));
      }
    } catch (const std::exception& e) {
      s.error = describe(e);
    }
    return s;
  }

  const CaseDefinition& definition(const Stencil& s, std::size_t k) const {
    return s.models[k]->definition();
  }

  /// Every stencil point's aerodynamics in the same piece at v as the case's: a difference
  /// across a table grid line is no derivative.
  bool in_piece(const Stencil& s, double v) const {
    const auto here = piece_signature(def_, v);
    for (std::size_t k = 0; k < s.models.size(); ++k)
      if (piece_signature(definition(s, k), v) != here) return false;
    return true;
  }

  static RationalForm form(const AeroelasticModel& m, const std::optional<NeutralSubspace>& neutral,
                           double v) {
    // Without the state blocks (F, A): the form needs only G1, G2 and the poles (root_locus.hpp).
    return rational_form(m.modal_system(v, 1.0, false), neutral, v);
  }
  RationalForm base_form(double v) const { return form(in_.model, neutral_, v); }
  RootPoint root_at(double v, Cplx p, const VectorXcd& z) const {
    return solve_root(base_form(v), p, z, in_.scale);
  }
  static bool repeated(const RootPoint& r) {
    return r.repeated || (r.converged && r.separation < kRepeatedRootSeparation);
  }

  /// The case's form at v with its exact derivative in the blowing level at fixed airspeed
  /// (SensitivityParameter::blowing_level): evaluate_derivative gives T_theta.
  RationalForm level_form(double v) const {
    return rational_form(in_.model.modal_system_derivative(v, 1.0, {0.0, 0.0, 1.0}, false), neutral_, v, 0.0);
  }

  /// dT/dtheta at (p, v): exact for the blowing level, else the stencil of whole systems.
  MatrixXcd dT(const Stencil& s, double v, Cplx p) const {
    MatrixXcd D = MatrixXcd::Zero(def_modes(), def_modes());
    if (s.parameter->blowing_level) {
      level_form(v).evaluate_derivative(p, D);
      return D;
    }
    for (std::size_t k = 0; k < s.models.size(); ++k)
      D += s.parameter->stencil[k].weight * form_at(form(*s.models[k], s.neutral[k], v), p);
    return D;
  }
  int def_modes() const { return in_.model.modes(); }

  /// zeta_theta of a root at v.
  double zeta_theta(const Stencil& s, const RootPoint& r, double v) const {
    return damping_derivative(r.p, eigenvalue_derivative(r, dT(s, v, r.p)));
  }

  /// The root near `guess` at v with zeta_V from T_V, a central difference over v +- d at fixed p
  /// (d = `step` v, or less inside the smooth piece).
  Local local(Cplx guess, const VectorXcd& z, double v, double step = kTransferStep) const {
    Local L;
    L.v = v;
    L.root = root_at(v, guess, z);
    if (!L.root.converged) return L;
    L.zeta = damping_ratio(L.root.p);
    const double d = smooth_half_width(def_, v, step * v);
    L.on_edge = d == 0.0;
    if (L.on_edge) return L;
    // T_V at fixed p, exact (forward mode through the assembly, roots.hpp).
    const RationalForm exact = rational_form(in_.model.modal_system_derivative(v, 1.0, {1.0, 0.0}, false), neutral_, v, 1.0);
    MatrixXcd TV;
    exact.evaluate_derivative(L.root.p, TV);
    L.dpdv = eigenvalue_derivative(L.root, TV);
    L.zeta_v = damping_derivative(L.root.p, L.dpdv);
    return L;
  }

  int mode_index(const std::string& label) const {
    const auto it = std::find(in_.labels.begin(), in_.labels.end(), label);
    return it == in_.labels.end() ? -1 : static_cast<int>(it - in_.labels.begin());
  }

  void add(const Stencil& s, const std::string& quantity, const std::string& mode, double v,
           double y, double derivative, std::string status) {
    const auto& p = *s.parameter;
    if (!s.error.empty()) {
      derivative = kNan;
      status = kFailed;
    }
    Sensitivity r;
    r.parameter = p.key;
    r.parameter_units = p.units;
    r.parameter_value = p.value;
    r.step = p.step;
    r.quantity = quantity;
    r.mode = mode;
    r.event_velocity = v;
    r.quantity_value = y;
    r.derivative = derivative;
    r.normalised = (p.value != 0 && y != 0 && std::isfinite(derivative)) ? p.value / y * derivative : kNan;
    r.status = std::move(status);
    rows_.push_back(std::move(r));
  }

  /// The same status and value for every parameter.
  void add_all(const std::string& quantity, const std::string& mode, double v, double y,
               double derivative, const std::string& status) {
    for (const auto& s : stencils_) add(s, quantity, mode, v, y, derivative, status);
  }

  // ---- crossings

  void crossing(const Crossing& c) {
    const std::string quantity = to_string(c.kind);
    if (c.at_sweep_start) return add_all(quantity, c.mode, c.velocity, c.velocity, 0.0, kSweepEnd);
    try {
      if (c.kind == CrossingKind::FlutterOnset || c.kind == CrossingKind::FlutterRecovery)
        flutter(c, quantity);
      else
        divergence(c, quantity);
    } catch (const std::exception&) {
      add_all(quantity, c.mode, c.velocity, c.velocity, kNan, kFailed);
    }
  }

  /// A flutter crossing, refined on the continuation to kCrossingTolerance (crossings.hpp):
  /// g(V, theta) = zeta + zeta_s = 0, dV_c/dtheta = -(zeta_theta + dzeta_s/dtheta) / zeta_V.
  void flutter(const Crossing& c, const std::string& quantity) {
    const int j = mode_index(c.mode);
    const auto guess = j >= 0 ? in_.root(j, c.velocity) : std::nullopt;
    if (!guess) return add_all(quantity, c.mode, c.velocity, c.velocity, kNan, kNotLocated);
    const double v = c.velocity;
    const Local L = local(guess->p, guess->z, v);
    std::string status = kOk;
    if (repeated(L.root))
      status = kRepeated;
    else if (!L.root.converged || std::abs(L.zeta + def_.structural_damping) > kCrossingCheck)
      status = kNotLocated;  // not the root the analysis crossed with
    else if (L.on_edge)
      status = kGridLine;
    else if (!(std::abs(L.zeta_v) * v > kTangencySlope))
      status = kTangency;
    if (status != kOk) return add_all(quantity, c.mode, v, v, kNan, status);
    for (const auto& s : stencils_) {
      if (!s.error.empty() || !in_piece(s, v)) {
        add(s, quantity, c.mode, v, v, kNan, kGridLine);
        continue;
      }
      const double zt = zeta_theta(s, L.root, v);
      add(s, quantity, c.mode, v, v, -(zt + s.zeta_s_slope) / L.zeta_v, kOk);
    }
  }

  /// A divergence-type crossing (a real root through zero, refined on the continuation): with
  /// X(V, theta) = T~(0) of the (deflated) form and w, x its left and right singular vectors of
  /// the least singular value, det X = 0 there and dV_d/dtheta = -(w^T X_theta x) / (w^T X_V x).
  void divergence(const Crossing& c, const std::string& quantity) {
    const double v = c.velocity;
    const auto zero = [](const RationalForm& f) { return form_at(f, 0.0).real().eval(); };
    const MatrixXd X = zero(base_form(v));
    const Eigen::JacobiSVD<MatrixXd> svd(X, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const int n = static_cast<int>(X.rows());
    const VectorXd left = svd.matrixU().col(n - 1), right = svd.matrixV().col(n - 1);
    const auto& sigma = svd.singularValues();
    std::string status = kOk;
    double xv = 0.0;
    const double d = smooth_half_width(def_, v, kTransferStep * v);
    if (n >= 2 && sigma(n - 2) <= 1e-10 * sigma(0))
      status = kRepeated;  // two real roots at zero at once
    else if (sigma(n - 1) > kCrossingCheck * sigma(0))
      status = kNotLocated;
    else if (d == 0.0)
      status = kGridLine;
    else {
      xv = left.dot((zero(base_form(v + d)) - zero(base_form(v - d))) * right) / (2 * d);
      if (!(std::abs(xv) * v > 1e-12 * sigma(0))) status = kTangency;
    }
    if (status != kOk) return add_all(quantity, c.mode, v, v, kNan, status);
    for (const auto& s : stencils_) {
      if (!s.error.empty() || !in_piece(s, v)) {
        add(s, quantity, c.mode, v, v, kNan, kGridLine);
        continue;
      }
      const MatrixXd Xt = dT(s, v, 0.0).real();
      add(s, quantity, c.mode, v, v, -left.dot(Xt * right) / xv, kOk);
    }
  }

  // ---- least damping

  struct Minimum {
    std::string status = kOk;
    double v = kNan, zeta = kNan;
    bool boundary = false;
    std::vector<double> value, location;  ///< per stencil
    std::vector<std::string> statuses;    ///< per stencil
    std::vector<std::string> location_statuses;  ///< per stencil (empty: as statuses)
  };
  static Minimum with_status(const char* status) {
    Minimum m;
    m.status = status;
    return m;
  }

  /// The derivatives of an oscillatory minimum of mode j near v0: at an end of the sweep, inside
  /// a smooth piece of the aerodynamic data (refined by Newton on zeta_V = 0, zeta_VV from second
  /// differences) or at a corner of the damping curve on a table grid line.
  Minimum oscillatory_minimum(int j, double v0) const {
    const auto guess = in_.root(j, v0);
    if (!guess) return with_status(kNotLocated);
    if (v0 == in_.velocity.front() || v0 == in_.velocity.back()) return boundary_minimum(*guess, v0);
    // At a grid line already (the analysis refined a corner): the corner between its sides.
    const double side = 1e-7 * v0;
    if (smooth_half_width(def_, v0, kMinimumStep * v0) < 1e-8 * v0)
      return corner_minimum(*guess, v0 - side, v0 + side);
    Cplx p = guess->p;
    VectorXcd z = guess->z;
    double v = v0, d = 0.0, zeta_vv = 0.0, last = kNan;
    Local L;
    RootPoint plus, minus;
    Minimum m = with_status(kNotLocated);
    for (int it = 0; it < 16; ++it) {
      d = smooth_half_width(def_, v, kMinimumStep * v);
      if (d < 1e-8 * v) return corner_minimum({p, z}, v - side, v + side);
      L = local(p, z, v);
      if (repeated(L.root)) return with_status(kRepeated);
      if (!L.root.converged || L.on_edge) break;
      // zeta_VV as the central difference of the analytic zeta_V (a second difference of zeta
      // itself would lose |zeta| eps / d^2 to rounding: too much at a flat minimum).
      const Local up = local(L.root.p + L.dpdv * d, L.root.z, v + d);
      const Local down = local(L.root.p - L.dpdv * d, L.root.z, v - d);
      plus = up.root;
      minus = down.root;
      if (repeated(plus) || repeated(minus)) return with_status(kRepeated);
      if (!plus.converged || !minus.converged) break;
      // Next to a grid line (no T_V step fits at v +- d): the second difference of zeta, enough
      // for the Newton steps towards a corner of the piece.
      zeta_vv = up.on_edge || down.on_edge
                    ? (damping_ratio(plus.p) - 2 * L.zeta + damping_ratio(minus.p)) / (d * d)
                    : (up.zeta_v - down.zeta_v) / (2 * d);
      // Concave here, or this piece's minimum beyond its edge: the least damping of the piece is
      // at its edge downhill, a corner of the damping curve on a table grid line.
      const double dv = zeta_vv > 0 ? -L.zeta_v / zeta_vv : (L.zeta_v > 0 ? -d : d);
      if (zeta_vv > 0 && converged(dv, v, last)) {
        m.status = kOk;
        break;
      }
      last = std::abs(dv);
      if (!(zeta_vv > 0) || !same_aero_piece(def_, v, v + dv)) {
        double in = v, out = v + dv;
        while (same_aero_piece(def_, v, out)) {
          if (std::abs(out - v) > 1e-2 * v) return with_status(kNotLocated);
          in = out;
          out = v + 2 * (out - v);
        }
        for (int k = 0; k < 200 && std::abs(out - in) > 1e-13 * v; ++k) {
          const double mid = 0.5 * (in + out);
          (same_aero_piece(def_, v, mid) ? in : out) = mid;
        }
        return corner_minimum({L.root.p, L.root.z}, std::min(in, out), std::max(in, out));
      }
      if (std::abs(v + dv - v0) > 1e-2 * v0) break;
      p = L.root.p + L.dpdv * dv;
      z = L.root.z;
      v += dv;
    }
    if (m.status != kOk) return m;
    m.v = v;
    m.zeta = L.zeta;
    location_derivatives(L.root, v, m);
    return m;
  }

  // ---- the location of an interior minimum: second derivatives of the root

  /// The rational form at v with its exact airspeed derivative (forward mode, roots.hpp).
  static RationalForm exact_form(const AeroelasticModel& m, const std::optional<NeutralSubspace>& neutral,
                                 double v) {
    return rational_form(m.modal_system_derivative(v, 1.0, {1.0, 0.0}, false), neutral, v, 1.0);
  }

  /// T, T_p, T_pp, T_V and T_Vp of an exact form at p. With c_j = 1 / (p - lambda_j):
  ///   T_V  = p^2 M' + p C' + K' - sum_j (Q_j' c_j + Q_j lambda_j' c_j^2)   (evaluate_derivative)
  ///   T_Vp = 2 p M' + C' + sum_j (Q_j' c_j^2 + 2 Q_j lambda_j' c_j^3).
  struct FormJet {
    MatrixXcd T, Tp, Tpp, TV, TVp;
  };
  static FormJet form_jet(const RationalForm& f, Cplx p) {
    FormJet j;
    f.evaluate(p, j.T, j.Tp, j.Tpp);
    derivative_jet(f, p, j.TV, j.TVp);
    return j;
  }
  /// T_t and T_tp of a form carrying its derivative along t (airspeed, or the blowing level).
  static void derivative_jet(const RationalForm& f, Cplx p, MatrixXcd& Tt, MatrixXcd& Ttp) {
    f.evaluate_derivative(p, Tt);
    const FormDerivative& d = *f.derivative;
    Ttp = (2.0 * p) * d.M.cast<Cplx>() + d.C.cast<Cplx>();
    for (std::size_t k = 0; k < f.poles.size(); ++k) {
      const Cplx c = 1.0 / (p - f.poles[k]);
      Ttp += (c * c) * d.Q[k].cast<Cplx>() + (2.0 * c * c * c * d.poles[k]) * f.Q[k].cast<Cplx>();
    }
  }

  /// zeta = -a / r of p = a + i b (r = |p|): its gradient and Hessian in (a, b), so that along
  /// any two directions with p_s, p_t and p_st
  ///   zeta_st = grad . p_st + [p_s]^T H [p_t].
  struct DampingJet {
    double ga, gb, haa, hab, hbb;
    explicit DampingJet(Cplx p) {
      const double a = p.real(), b = p.imag(), r = std::abs(p), r3 = r * r * r, r5 = r3 * r * r;
      ga = -b * b / r3;
      gb = a * b / r3;
      haa = 3 * a * b * b / r5;
      hab = b * (b * b - 2 * a * a) / r5;
      hbb = a / r3 - 3 * a * b * b / r5;
    }
    double first(Cplx dp) const { return ga * dp.real() + gb * dp.imag(); }
    double second(Cplx ps, Cplx pt, Cplx pst) const {
      return first(pst) + haa * ps.real() * pt.real() + hab * (ps.real() * pt.imag() + ps.imag() * pt.real()) +
             hbb * ps.imag() * pt.imag();
    }
  };

  /// The location derivative of the interior minimum of zeta at (r, v) (zeta_V = 0 there):
  ///   dV*/dtheta = -zeta_Vtheta / zeta_VV,
  /// with the second derivatives of the root from the bordered system of F(z, p) = [T(p) z;
  /// z0^H z - 1] = 0 (z0 the root's unit vector), J = [T, T_p z; z0^H, 0]:
  ///   J [z_s; p_s] = -[T_s z; 0]                                              (s = V, theta)
  ///   J [z_st; p_st] = -[T_st z + p_t T_sp z + p_s T_tp z + p_s p_t T_pp z
  ///                      + (T_s + p_s T_p) z_t + (T_t + p_t T_p) z_s; 0],
  /// T_V and T_Vp exact (forward mode), T_VV the central difference of the exact T_V at fixed p
  /// over v +- delta inside the smooth piece (Richardson: v +- delta and v +- delta / 2), and
  /// T_theta, T_thetap, T_Vtheta the parameter's stencil of T, T_p and the exact T_V at v (for the
  /// blowing level: T_theta, T_thetap exact, T_Vtheta their T_theta's central difference in v,
  /// Richardson as T_VV).
  /// Also the least damping's zeta_theta (envelope theorem). Per stencil into m.
  void location_derivatives(const RootPoint& r, double v, Minimum& m) const {
    const Cplx p = r.p;
    const VectorXcd& z = r.z;
    const int n = def_modes();
    const RationalForm base = exact_form(in_.model, neutral_, v);
    const FormJet J0 = form_jet(base, p);
    // T_VV: central differences of the exact T_V over v +- delta and v +- delta / 2.
    const double delta = smooth_half_width(def_, v, kCurvatureStep * v);
    const auto tv_at = [&](double x) {
      MatrixXcd TV;
      exact_form(in_.model, neutral_, x).evaluate_derivative(p, TV);
      return TV;
    };
    const auto central = [&](const auto& at, double h) -> MatrixXcd { return (at(v + h) - at(v - h)) / (2 * h); };
    const auto richardson = [&](const MatrixXcd& wide, const MatrixXcd& narrow) -> MatrixXcd {
      return (4.0 * narrow - wide) / 3.0;
    };
    const MatrixXcd wide = central(tv_at, delta);
    const MatrixXcd TVV = richardson(wide, central(tv_at, 0.5 * delta));
    // The bordered Jacobian.
    MatrixXcd B = MatrixXcd::Zero(n + 1, n + 1);
    B.topLeftCorner(n, n) = J0.T;
    B.topRightCorner(n, 1) = J0.Tp * z;
    B.bottomLeftCorner(1, n) = z.adjoint();
    const Eigen::PartialPivLU<MatrixXcd> lu(B);
    const auto solve = [&](const VectorXcd& top) {
      VectorXcd rhs = VectorXcd::Zero(n + 1);
      rhs.head(n) = -top;
      return lu.solve(rhs).eval();
    };
    const VectorXcd xV = solve(J0.TV * z);
    const VectorXcd zV = xV.head(n);
    const Cplx pV = xV(n);
    const VectorXcd common = J0.TV * zV + pV * (J0.Tp * zV);  // (T_V + p_V T_p) z_V
    const auto curvature = [&](const MatrixXcd& tvv) {
      const VectorXcd top = tvv * z + 2.0 * pV * (J0.TVp * z) + pV * pV * (J0.Tpp * z) + 2.0 * common;
      return solve(top)(n);
    };
    const DampingJet zeta(p);
    const double zeta_vv = zeta.second(pV, pV, curvature(TVV));
    const double check_vv = zeta.second(pV, pV, curvature(wide));
    const bool curved = delta > 0 && zeta_vv > 0 && check_vv > 0;

    for (const auto& s : stencils_) {
      const bool ok = s.error.empty() && in_piece(s, v);
      m.statuses.push_back(ok ? kOk : kGridLine);
      if (!ok) {
        m.value.push_back(kNan);
        m.location.push_back(kNan);
        m.location_statuses.push_back(kGridLine);
        continue;
      }
      // T_theta, T_thetap and T_Vtheta (for the blowing level also T_Vtheta's plain central
      // difference, the check of its Richardson value as `wide` is of T_VV's).
      MatrixXcd Tt = MatrixXcd::Zero(n, n), Ttp = Tt, TVt = Tt, TVt_check;
      const bool level = s.parameter->blowing_level;
      if (level) derivative_jet(level_form(v), p, Tt, Ttp);
      for (std::size_t k = 0; !level && k < s.models.size(); ++k) {
        const double w = s.parameter->stencil[k].weight;
        const bool own = s.models[k] == &in_.model;
        const FormJet Jk = own ? J0 : [&] {
          FormJet j;
          const RationalForm f = exact_form(*s.models[k], s.neutral[k], v);
          f.evaluate(p, j.T, j.Tp);
          f.evaluate_derivative(p, j.TV);
          return j;
        }();
        Tt += w * Jk.T;
        Ttp += w * Jk.Tp;
        TVt += w * Jk.TV;
      }
      const VectorXcd xt = solve(Tt * z);
      const VectorXcd zt = xt.head(n);
      const Cplx pt = xt(n);
      m.value.push_back(zeta.first(pt));
      if (!curved) {
        m.location.push_back(kNan);
        m.location_statuses.push_back(kIllConditioned);
        continue;
      }
      if (level) {
        const auto tt_at = [&](double x) { return dT(s, x, p); };
        TVt_check = central(tt_at, delta);
        TVt = richardson(TVt_check, central(tt_at, 0.5 * delta));
      }
      const auto zeta_vt = [&](const MatrixXcd& tvt) {
        const VectorXcd top = tvt * z + pt * (J0.TVp * z) + pV * (Ttp * z) + pV * pt * (J0.Tpp * z) +
                              J0.TV * zt + pV * (J0.Tp * zt) + Tt * zV + pt * (J0.Tp * zV);
        return zeta.second(pV, pt, solve(top)(n));
      };
      const double vt = zeta_vt(TVt);
      const double location = -vt / zeta_vv, check = -(level ? zeta_vt(TVt_check) : vt) / check_vv;
      const double theta = s.parameter->value != 0 ? std::abs(s.parameter->value) : 1.0;
      const bool agree = std::abs(location - check) <=
                         std::max(kLocationAgreement * std::abs(location), 1e-9 * v / theta);
      m.location.push_back(agree ? location : kNan);
      m.location_statuses.push_back(agree ? kOk : kIllConditioned);
    }
  }

  /// A minimum at the first or last airspeed: its location stays there.
  Minimum boundary_minimum(const RootGuess& guess, double v0) const {
    Minimum m;
    m.boundary = true;
    const RootPoint r = root_at(v0, guess.p, guess.z);
    if (repeated(r)) return with_status(kRepeated);
    if (!r.converged) return with_status(kNotLocated);
    m.v = v0;
    m.zeta = damping_ratio(r.p);
    for (const auto& s : stencils_) {
      const bool ok = s.error.empty() && in_piece(s, v0);
      m.value.push_back(ok ? zeta_theta(s, r, v0) : kNan);
      m.location.push_back(0.0);
      m.statuses.push_back(ok ? kOk : kGridLine);
    }
    return m;
  }

  /// A minimum at the grid line between airspeeds a < b (a corner: the damping decreases up to
  /// it and increases after). The aerodynamic data are continuous across the line, so the
  /// system is smooth along it: the minimum moves with the line, V_k(theta), and
  ///   dzeta*/dtheta = d zeta(p) for dp = -(y^H D z)/(y^H T_p z), D = sum_k w_k T_k(p; V_k(theta_k)),
  ///   dV*/dtheta = sum_k w_k V_k(theta_k),
  /// the stencil of the system taken along the line (each point at its own line crossing).
  Minimum corner_minimum(const RootGuess& guess, double a, double b) const {
    const GridLine line = grid_line_between(def_, a, b);
    if (line.index < 0) return with_status(kGridLine);
    const double vk = on_grid_line(def_, line, a, b);
    if (!std::isfinite(vk)) return with_status(kGridLine);
    const RootPoint r = root_at(vk, guess.p, guess.z);
    if (repeated(r)) return with_status(kRepeated);
    if (!r.converged) return with_status(kNotLocated);
    // One-sided slopes: a corner minimum has zeta falling before the line and rising after.
    const double e = 1e-6 * vk;
    const auto zeta_at = [&](double v) { return damping_ratio(root_at(v, r.p, r.z).p); };
    // The secants over [vk - e, vk] and [vk, vk + e]: zeta is continuous at the line and smooth on
    // either side of it (each side one piece up to 1e-9 vk of the line, which on_grid_line
    // locates to rounding).
    const double here = damping_ratio(r.p), inner = 1e-3 * e;
    const double before = here - zeta_at(vk - e), after = zeta_at(vk + e) - here;
    if (!(before < 0 && after > 0) || !same_aero_piece(def_, vk - e, vk - inner) ||
        !same_aero_piece(def_, vk + inner, vk + e))
      return with_status(kNotLocated);
    Minimum m;
    m.v = vk;
    m.zeta = damping_ratio(r.p);
    const int n = def_modes();
    for (const auto& s : stencils_) {
      MatrixXcd D = MatrixXcd::Zero(n, n);
      double location = 0.0;
      bool ok = s.error.empty();
      for (std::size_t k = 0; ok && k < s.models.size(); ++k) {
        const double w = s.parameter->stencil[k].weight;
        const double vk_k = s.parameter->stencil[k].definition
                                ? on_grid_line(definition(s, k), line, vk * (1 - 1e-3), vk * (1 + 1e-3))
                                : vk;
        ok = std::isfinite(vk_k);
        if (!ok) break;
        location += w * vk_k;
        D += w * form_at(form(*s.models[k], s.neutral[k], vk_k), r.p);
      }
      m.statuses.push_back(ok ? kOk : kGridLine);
      m.value.push_back(ok ? damping_derivative(r.p, eigenvalue_derivative(r, D)) : kNan);
      m.location.push_back(ok ? location : kNan);
    }
    return m;
  }

  /// The grid point of mode j's least oscillatory damping (for required damping when the least
  /// damping overall is a real root); -1 when the mode is never oscillatory.
  int least_oscillatory_point(int j) const {
    int best = -1;
    for (int k = 0; k < static_cast<int>(in_.velocity.size()); ++k) {
      const Cplx p = in_.eigenvalue(k, j);
      if (std::abs(p.imag()) <= 1e-9 * std::abs(p)) continue;
      if (best < 0 || damping_ratio(p) < damping_ratio(in_.eigenvalue(best, j))) best = k;
    }
    return best;
  }

  /// Rows of one quantity of a refined minimum for every parameter: `values` per stencil.
  void add_minimum(const char* quantity, const std::string& mode, const Minimum& m, double v,
                   double y, const std::vector<double>& values, double sign, bool location) {
    for (std::size_t i = 0; i < stencils_.size(); ++i) {
      if (m.status != kOk) {
        add(stencils_[i], quantity, mode, v, y, kNan, m.status);
        continue;
      }
      // The location of a minimum at an end of the sweep stays there, whatever the parameter
      // does to the aerodynamic data at that airspeed (boundary_minimum's location is 0).
      const std::string& own = location && !m.location_statuses.empty() ? m.location_statuses[i] : m.statuses[i];
      const std::string status = location && m.boundary ? kSweepEnd : own;
      add(stencils_[i], quantity, mode, m.v, y, sign * values[i], status);
    }
  }

  void minimum(const MinDamping& md) {
    const int j = mode_index(md.mode);
    const double required = md.required_structural_damping;
    const bool real = std::abs(md.damping) == 1.0;
    constexpr const char* kValue = "least_damping";
    constexpr const char* kWhere = "least_damping_velocity";
    constexpr const char* kRequired = "required_structural_damping";
    // The oscillatory minimum: the least damping itself, or (when that is a real root) the one
    // required damping refers to, refined from its grid point.
    Minimum m = with_status(kNotLocated);
    const int k = real ? (j >= 0 ? least_oscillatory_point(j) : -1) : -2;
    const double start = k >= 0 ? in_.velocity[static_cast<std::size_t>(k)] : md.velocity;
    const double target = real ? -required : md.damping;
    // A pair that splits on the positive real axis: its damping runs to -1 at the split, so the
    // required damping is pinned at 1, whatever the parameter does while the split stays on that
    // side (and whatever the grid: the least oscillatory airspeed of the sweep is only near it).
    const bool pinned = real && required == 1.0;
    if (j >= 0 && k != -1 && (!real || required > 0) && !pinned) {
      try {
        m = oscillatory_minimum(j, start);
      } catch (const std::exception&) {
        m = with_status(kFailed);
      }
      // The refined minimum must be the analysis' (within its refinement tolerance).
      if (m.status == kOk && std::abs(m.zeta - target) > 1e-8 + 1e-6 * std::abs(target))
        m.status = kNotLocated;
    }
    if (real) {  // zeta = -1 or +1 on a real root: constant
      add_all(kValue, md.mode, md.velocity, md.damping, 0.0, kRealRoot);
      const bool at_start = md.velocity == in_.velocity.front();
      add_all(kWhere, md.mode, md.velocity, md.velocity, at_start ? 0.0 : kNan,
              at_start ? kSweepEnd : kRealRoot);
    } else {
      add_minimum(kValue, md.mode, m, md.velocity, m.status == kOk ? m.zeta : md.damping, m.value, 1.0, false);
      add_minimum(kWhere, md.mode, m, md.velocity, m.status == kOk ? m.v : md.velocity, m.location, 1.0, true);
    }
    // Required damping max(0, -min zeta) over the oscillatory airspeeds.
    if (required == 0.0) return add_all(kRequired, md.mode, md.velocity, 0.0, 0.0, kOk);
    if (pinned) return add_all(kRequired, md.mode, md.velocity, 1.0, 0.0, kRealRoot);
    add_minimum(kRequired, md.mode, m, md.velocity, m.status == kOk ? -m.zeta : required, m.value, -1.0, false);
  }

  const SensitivityInputs& in_;
  const CaseDefinition& def_;
  std::optional<NeutralSubspace> neutral_;
  NelsonModes nelson_;  ///< the structure's bordered mode systems, shared by the parameters
  std::vector<Stencil> stencils_;
  std::vector<Sensitivity> rows_;
};

}  // namespace sensitivity_detail

std::vector<Sensitivity> compute_sensitivities(const SensitivityInputs& in) {
  if (in.model.definition().sensitivities.empty()) return {};
  return sensitivity_detail::Engine(in).run();
}

}  // namespace ccflutter::stability
