#include "ccflutter/structure/beam_element.hpp"

namespace ccflutter::structure {

ElementShape element_shape(double l, double xi) {
  const double x2 = xi * xi, x3 = x2 * xi;
  ElementShape n = ElementShape::Zero();
  // Hermite cubics in w, their slope along s, and linear twist.
  n.row(0) << 1 - 3 * x2 + 2 * x3, l * (xi - 2 * x2 + x3), 0, 3 * x2 - 2 * x3, l * (-x2 + x3), 0;
  n.row(1) << (-6 * xi + 6 * x2) / l, 1 - 4 * xi + 3 * x2, 0, (6 * xi - 6 * x2) / l,
      -2 * xi + 3 * x2, 0;
  n.row(2) << 0, 0, 1 - xi, 0, 0, xi;
  return n;
}

BeamElementMatrices beam_element(double l, const BeamSection& s) {
  BeamElementMatrices e;
  e.stiffness_bending.setZero();
  e.stiffness_torsion.setZero();
  e.mass.setZero();
  const int w[4] = {0, 1, 3, 4};  // bending DOFs within the element
  const int t[2] = {2, 5};        // torsion DOFs

  const double l2 = l * l, l3 = l2 * l;
  const double kb[4][4] = {{12, 6 * l, -12, 6 * l},
                           {6 * l, 4 * l2, -6 * l, 2 * l2},
                           {-12, -6 * l, 12, -6 * l},
                           {6 * l, 2 * l2, -6 * l, 4 * l2}};
  const double mb[4][4] = {{156, 22 * l, 54, -13 * l},
                           {22 * l, 4 * l2, 13 * l, -3 * l2},
                           {54, 13 * l, 156, -22 * l},
                           {-13 * l, -3 * l2, -22 * l, 4 * l2}};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      e.stiffness_bending(w[i], w[j]) = s.EI / l3 * kb[i][j];
      e.mass(w[i], w[j]) = s.mass_per_length * l / 420.0 * mb[i][j];
    }
  const double kt[2][2] = {{1, -1}, {-1, 1}};
  const double mt[2][2] = {{2, 1}, {1, 2}};
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) {
      e.stiffness_torsion(t[i], t[j]) = s.GJ / l * kt[i][j];
      e.mass(t[i], t[j]) = s.inertia_per_length * l / 6.0 * mt[i][j];
    }

  // Inertial coupling: the CG moves by w - x_theta b phi, so T has -S w' phi'; the block
  // -S int N_w^T N_phi ds is a quartic, integrated exactly by 3-point Gauss.
  const double gp[3] = {0.5 - 0.5 * std::sqrt(0.6), 0.5, 0.5 + 0.5 * std::sqrt(0.6)};
  const double gw[3] = {5.0 / 18.0, 8.0 / 18.0, 5.0 / 18.0};
  for (int g = 0; g < 3; ++g) {
    const ElementShape n = element_shape(l, gp[g]);
    const ElementMatrix c = -s.static_moment * gw[g] * l *
                            (n.row(0).transpose() * n.row(2) + n.row(2).transpose() * n.row(0));
    e.mass += c;
  }
  return e;
}

}  // namespace ccflutter::structure
