#pragma once
// Assembled structural model of a case: a cantilevered wing, a wing on a rigid fuselage in
// pitch and plunge (half aircraft, MODEL.md §1, paper Eq. 8), or a 2-D typical section.

#include <vector>

#include <Eigen/Dense>
#include <Eigen/Sparse>

#include "ccflutter/structure/properties.hpp"

namespace ccflutter::structure {

enum class Support { Cantilever, Aircraft, Section };
const char* to_string(Support s);

/// One aerodynamic strip: the Gauss point of an element (one-point rule, paper), or the section.
struct Strip {
  int element;              ///< element index from the root (0 for the section)
  double station;           ///< s of the Gauss point along the EA [ft or m]
  double weight;            ///< quadrature weight = element length (1 per unit span for a section)
  Eigen::VectorXi dofs;     ///< indices into the full nodal DOF vector
  Eigen::MatrixXd shape;    ///< 3 x dofs: rows w, w', phi at the Gauss point
};

struct StructuralModel {
  Support support;
  int full_dofs;     ///< nodal DOFs [w, w', phi] of every node, root included
  int rigid_dofs;    ///< leading free DOFs that are rigid-body coordinates (w0, theta0): 0 or 2
  Eigen::SparseMatrix<double> mass;               ///< on the free DOFs
  Eigen::SparseMatrix<double> stiffness;          ///< on the free DOFs
  Eigen::SparseMatrix<double> stiffness_bending;  ///< EI (or plunge spring) part
  Eigen::SparseMatrix<double> stiffness_torsion;  ///< GJ (or pitch spring) part
  Eigen::SparseMatrix<double> to_full;            ///< T: q_full = T q_free
  std::vector<Strip> strips;
  /// Exact rigid-body motions on the free DOFs (aircraft only): unit plunge, unit pitch.
  Eigen::VectorXd rigid_plunge, rigid_pitch;

  int free_dofs() const { return static_cast<int>(mass.rows()); }
};

/// Uniform beam mesh of `wing`; `fuselage` is required for Support::Aircraft.
StructuralModel build_wing_model(const WingProperties& wing, Support support,
                                 const FuselageProperties* fuselage = nullptr);

/// Two-DOF typical section [h (w up), theta]; one strip of unit weight.
StructuralModel build_section_model(const SectionProperties& section);

}  // namespace ccflutter::structure
