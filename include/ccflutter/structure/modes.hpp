#pragma once
// In-vacuo modes K phi = w^2 M phi (MODEL.md §1): mass-normalised elastic modes labelled by
// dominant strain energy (1B, 2B, 1T, ...), plus for an aircraft the two exact rigid-body
// modes (PL: unit plunge; PT: unit pitch mass-orthogonalised against PL).

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "ccflutter/structure/structural_model.hpp"

namespace ccflutter::structure {

enum class ModeKind { Bending, Torsion, Rigid };
const char* to_string(ModeKind k);

struct ModeInfo {
  std::string label;       ///< 1B, 2B, 1T, ... or PL, PT
  ModeKind kind;
  double frequency;        ///< natural frequency [rad/s] (0 for rigid modes)
  double bending_fraction; ///< share of the strain energy in bending (0 for rigid modes)
};

enum class EigenMethod { Automatic, Dense, ShiftInvert };

struct ModalBasis {
  /// Retained modes on the free DOFs, columns mass-normalised: rigid first (PL, PT), then elastic.
  Eigen::MatrixXd shapes;
  /// The same modes on the full nodal DOF vector (T * shapes).
  Eigen::MatrixXd shapes_full;
  std::vector<ModeInfo> modes;
  int rigid_modes = 0;  ///< number of leading rigid-body columns (0 or 2)
};

/// Dense solve up to this many free DOFs (Automatic); Spectra shift-invert above. The dense
/// generalized solve is accurate only to eps * w_max^2 in w^2, which grows as N^4 with the mesh.
constexpr int kDenseEigenLimit = 120;

/// The exact rigid-body modes of an aircraft model (free DOFs x 2): unit plunge, then unit pitch
/// mass-orthogonalised against it, both mass-normalised (compute_modes' first two columns).
Eigen::MatrixXd rigid_mode_shapes(const StructuralModel& model);

/// The first `elastic_modes` elastic modes (and, for an aircraft, the rigid pair).
/// Throws NumericalError if the eigensolver does not converge.
ModalBasis compute_modes(const StructuralModel& model, int elastic_modes,
                         EigenMethod method = EigenMethod::Automatic);

}  // namespace ccflutter::structure
