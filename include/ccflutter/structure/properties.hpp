#pragma once
// Structural inputs (MODEL.md §1, §6), in the units of the case (US or SI).

#include <vector>

namespace ccflutter::structure {

/// A concentrated store on the wing.
struct PointMass {
  double station;  ///< along the EA from the root [ft or m]
  double mass;     ///< [slug or kg]
  double inertia;  ///< pitch inertia about its own CG [slug ft^2 or kg m^2]
  double offset;   ///< CG aft of the EA [ft or m]
};

/// One side of a uniform wing (beam along the elastic axis).
struct WingProperties {
  double semispan;            ///< R, along the EA [ft or m]
  double chord;               ///< c, normal to the EA [ft or m]
  double sweep = 0.0;         ///< Lambda [rad], positive aft
  double root_offset = 0.0;   ///< y_w: root EA point aft of the aircraft CG [ft or m]
  double elastic_axis = 0.0;  ///< a: EA aft of mid-chord [semichords]
  double cg_offset = 0.0;     ///< x_theta: section CG aft of the EA [semichords]
  double mass_per_length;     ///< m [slug/ft or kg/m]
  double inertia_per_length;  ///< I_theta about the EA per length [slug ft or kg m]
  double EI;                  ///< bending stiffness [lbf ft^2 or N m^2]
  double GJ;                  ///< torsion stiffness [lbf ft^2 or N m^2]
  int elements;               ///< number of beam elements
  std::vector<PointMass> point_masses;
};

/// Whole-aircraft rigid fuselage about the aircraft CG (halved internally).
struct FuselageProperties {
  double mass;           ///< [slug or kg]
  double pitch_inertia;  ///< about the CG [slug ft^2 or kg m^2]
};

/// 2-D typical section (textbook), per unit span.
struct SectionProperties {
  double semichord;        ///< b [ft or m]
  double elastic_axis;     ///< a [semichords aft of mid-chord]
  double cg_offset;        ///< x_theta [semichords aft of the EA]
  double r2;               ///< (radius of gyration about the EA / b)^2
  double mass_per_length;  ///< m [slug/ft or kg/m]
  double omega_h;          ///< uncoupled plunge frequency [rad/s]
  double omega_theta;      ///< uncoupled pitch frequency [rad/s]
};

}  // namespace ccflutter::structure
