#include "ccflutter/structure/structural_model.hpp"

#include <cmath>

#include <fmt/format.h>

#include "ccflutter/core/error.hpp"
#include "ccflutter/structure/beam_element.hpp"

namespace ccflutter::structure {

const char* to_string(Support s) {
  switch (s) {
    case Support::Cantilever: return "cantilever";
    case Support::Aircraft: return "aircraft";
    case Support::Section: return "section";
  }
  return "?";
}

namespace {

using Triplets = std::vector<Eigen::Triplet<double>>;

/// The root condition q_full = T q_free row by row (paper Eq. 8, MODEL §1): full DOF i >= 3 is
/// free DOF rigid + i - 3; the root node's w, w', phi (i < 3) are combinations of the rigid
/// (w0, theta0) of an aircraft, and clamped (no free DOF) on a cantilever.
struct RootCondition {
  int rigid = 0;
  double offset = 0.0, sin_sweep = 0.0, cos_sweep = 1.0;

  /// Calls f(free DOF, T(i, free DOF)) for every entry of row i of T, in ascending column order.
  template <class F>
  void row(int i, F&& f) const {
    if (i >= 3) return f(rigid + i - 3, 1.0);
    if (rigid == 0) return;
    if (i == 0) {  // w_root = w0 - y_w theta0
      f(0, 1.0);
      f(1, -offset);
    } else {       // w'_root = -theta0 sin(sweep), phi_root = theta0 cos(sweep)
      f(1, i == 1 ? -sin_sweep : cos_sweep);
    }
  }
};

/// Adds T^T m T of an element matrix on full DOFs first_dof.. to the free-DOF triplets (the
/// triple product T^T K T of the assembled matrix, entry by entry: setFromTriplets sums them).
void scatter(Triplets& out, const ElementMatrix& m, int first_dof, const RootCondition& root) {
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) {
      if (m(i, j) == 0.0) continue;
      root.row(first_dof + i, [&](int a, double ta) {
        root.row(first_dof + j, [&](int b, double tb) { out.emplace_back(a, b, ta * m(i, j) * tb); });
      });
    }
}

Eigen::SparseMatrix<double> from_triplets(int n, const Triplets& t) {
  Eigen::SparseMatrix<double> m(n, n);
  m.setFromTriplets(t.begin(), t.end());
  return m;
}

/// Point mass: the store CG moves by w - d phi; its own inertia adds I_p phi'^2 / 2.
void add_point_mass(Triplets& out, const PointMass& p, double length, int elements,
                    const RootCondition& root) {
  const double l = length / elements;
  int e = std::min(elements - 1, static_cast<int>(std::floor(p.station / l)));
  e = std::max(e, 0);
  const ElementShape n = element_shape(l, p.station / l - e);
  const Eigen::Matrix<double, 1, 6> nw = n.row(0), nphi = n.row(2);
  const ElementMatrix m = p.mass * nw.transpose() * nw -
                          p.mass * p.offset * (nw.transpose() * nphi + nphi.transpose() * nw) +
                          (p.inertia + p.mass * p.offset * p.offset) * nphi.transpose() * nphi;
  scatter(out, m, 3 * e, root);
}

/// T for the root condition: cantilever (root clamped) or aircraft (paper Eq. 8, MODEL §1).
Eigen::SparseMatrix<double> root_transformation(const WingProperties& w, Support support,
                                                int nodes) {
  const int full = 3 * nodes;
  const int rigid = support == Support::Aircraft ? 2 : 0;
  const int free = rigid + full - 3;
  Triplets t;
  if (support == Support::Aircraft) {
    t.emplace_back(0, 0, 1.0);               // w_root = w0 - y_w theta0
    t.emplace_back(0, 1, -w.root_offset);
    t.emplace_back(1, 1, -std::sin(w.sweep));  // w'_root = -theta0 sin(sweep)
    t.emplace_back(2, 1, std::cos(w.sweep));   // phi_root = theta0 cos(sweep)
  }
  for (int i = 3; i < full; ++i) t.emplace_back(i, rigid + i - 3, 1.0);
  Eigen::SparseMatrix<double> T(full, free);
  T.setFromTriplets(t.begin(), t.end());
  return T;
}

}  // namespace

StructuralModel build_wing_model(const WingProperties& w, Support support,
                                 const FuselageProperties* fuselage) {
  if (support == Support::Section) throw Error("build_wing_model: a section has no wing");
  if (support == Support::Aircraft && fuselage == nullptr)
    throw Error("build_wing_model: an aircraft needs fuselage properties");
  const int ne = w.elements, nodes = ne + 1, full = 3 * nodes;
  const double l = w.semispan / ne;
  const BeamSection section{w.mass_per_length, w.inertia_per_length,
                            w.mass_per_length * w.cg_offset * 0.5 * w.chord, w.EI, w.GJ};
  const BeamElementMatrices em = beam_element(l, section);

  StructuralModel m;
  m.support = support;
  m.full_dofs = full;
  m.rigid_dofs = support == Support::Aircraft ? 2 : 0;
  m.to_full = root_transformation(w, support, nodes);
  // Assembled directly on the free DOFs (T^T K T element by element, no sparse triple product).
  const RootCondition root{m.rigid_dofs, w.root_offset, std::sin(w.sweep), std::cos(w.sweep)};
  const int nf = m.rigid_dofs + full - 3;
  Triplets tm, tb, tt;
  tm.reserve(static_cast<std::size_t>(36 * ne + 36 * w.point_masses.size()));
  tb.reserve(static_cast<std::size_t>(36 * ne));
  tt.reserve(static_cast<std::size_t>(36 * ne));
  for (int e = 0; e < ne; ++e) {
    scatter(tm, em.mass, 3 * e, root);
    scatter(tb, em.stiffness_bending, 3 * e, root);
    scatter(tt, em.stiffness_torsion, 3 * e, root);
  }
  for (const auto& p : w.point_masses) add_point_mass(tm, p, w.semispan, ne, root);
  m.mass = from_triplets(nf, tm);
  m.stiffness_bending = from_triplets(nf, tb);
  m.stiffness_torsion = from_triplets(nf, tt);
  if (support == Support::Aircraft) {
    // Half fuselage at O (MODEL §1): m_f/2 on w0, I_f/2 on theta0.
    m.mass.coeffRef(0, 0) += 0.5 * fuselage->mass;
    m.mass.coeffRef(1, 1) += 0.5 * fuselage->pitch_inertia;
  }
  m.stiffness = m.stiffness_bending + m.stiffness_torsion;
  m.mass.makeCompressed();
  m.stiffness.makeCompressed();

  const ElementShape mid = element_shape(l, 0.5);
  for (int e = 0; e < ne; ++e) {
    Strip s{e, (e + 0.5) * l, l, Eigen::VectorXi::LinSpaced(6, 3 * e, 3 * e + 5), mid};
    m.strips.push_back(std::move(s));
  }

  if (support == Support::Aircraft) {
    // Exact rigid motions of the half aircraft on the free DOFs.
    const int nf = m.free_dofs();
    m.rigid_plunge = Eigen::VectorXd::Zero(nf);
    m.rigid_pitch = Eigen::VectorXd::Zero(nf);
    m.rigid_plunge(0) = 1.0;
    m.rigid_pitch(1) = 1.0;
    for (int i = 1; i < nodes; ++i) {
      const int k = 2 + 3 * (i - 1);
      const double s = i * l;
      m.rigid_plunge(k) = 1.0;
      m.rigid_pitch(k) = -(w.root_offset + s * std::sin(w.sweep));  // w = -x theta0
      m.rigid_pitch(k + 1) = -std::sin(w.sweep);
      m.rigid_pitch(k + 2) = std::cos(w.sweep);
    }
  }
  return m;
}

StructuralModel build_section_model(const SectionProperties& s) {
  const double b = s.semichord, m = s.mass_per_length;
  const double S = m * s.cg_offset * b, I = m * s.r2 * b * b;
  StructuralModel model;
  model.support = Support::Section;
  model.full_dofs = 3;  // [w, w', phi] of the section; w' = 0
  model.rigid_dofs = 0;
  Eigen::MatrixXd M(2, 2), Kb = Eigen::MatrixXd::Zero(2, 2), Kt = Eigen::MatrixXd::Zero(2, 2);
  M << m, -S, -S, I;  // CG at w - x_theta b theta
  Kb(0, 0) = m * s.omega_h * s.omega_h;
  Kt(1, 1) = I * s.omega_theta * s.omega_theta;
  model.mass = M.sparseView();
  model.stiffness_bending = Kb.sparseView();
  model.stiffness_torsion = Kt.sparseView();
  model.stiffness = (Kb + Kt).sparseView();
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(3, 2);
  T(0, 0) = 1.0;
  T(2, 1) = 1.0;
  model.to_full = T.sparseView();
  model.strips.push_back(Strip{0, 0.0, 1.0, Eigen::VectorXi::LinSpaced(3, 0, 2),
                               Eigen::MatrixXd::Identity(3, 3)});
  return model;
}

}  // namespace ccflutter::structure
