#pragma once
// Everything the physics needs to know about one case, in the units of the case. Built by the
// study layer from a config; the physics layers never see YAML.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ccflutter/aero/airfoil_table.hpp"
#include "ccflutter/aero/blowing.hpp"
#include "ccflutter/aero/section_model.hpp"
#include "ccflutter/aero/tail.hpp"
#include "ccflutter/core/units.hpp"
#include "ccflutter/structure/properties.hpp"
#include "ccflutter/structure/structural_model.hpp"

namespace ccflutter::stability {

/// How structural damping enters (MODEL.md §4).
enum class StructuralDampingModel {
  Threshold,  ///< eigenvalues without it; a mode is unstable where zeta < -zeta_s (paper)
  Modal,      ///< adds 2 zeta_s w_i to the modal damping (to verify required damping)
};

/// Below the compressible model's lowest normal Mach number (MODEL.md §3).
enum class LowMachPolicy { Error, Incompressible };

/// Which slope enters Leishman's circulatory pitch-rate couple (MODEL.md §3).
enum class PitchRateMoment { Unblown, Table };

struct FlightCondition {
  double density;                ///< [slug/ft^3 or kg/m^3]
  double speed_of_sound;         ///< [ft/s or m/s]
  std::vector<double> velocities;  ///< true airspeeds, strictly increasing [ft/s or m/s]
  double alpha_deg = 0.0;        ///< wing angle of attack: picks the airfoil data point [deg]
};

struct AeroOptions {
  aero::AeroModel model = aero::AeroModel::Leishman;
  PitchRateMoment pitch_rate_moment = PitchRateMoment::Unblown;
  LowMachPolicy low_mach = LowMachPolicy::Error;
  aero::IndicialCoefficients coefficients;
};

/// How the aerodynamic states enter the state matrix (MODEL.md §4; performance issue).
enum class SolverKind {
  /// Strips that share their aerodynamic poles (uniform chord and normal Mach) aggregate exactly
  /// into one set of states per pole and retained mode: 2n + poles*n states, independent of the
  /// mesh. Falls back to Full when the strips do not share poles (recorded in the case).
  Reduced,
  Full,  ///< every strip keeps its own states: 2n + 8 N_elements (Eq. 18 as printed)
};

/// Mode-tracking controls (stability/tracking.hpp).
struct TrackingOptions {
  double min_confidence = 0.3;  ///< below this a step is halved locally
  int max_halvings = 6;         ///< then the point is flagged
  /// Continuation step control: prediction error accepted per step, relative to the root's size
  /// (stability/continuation.hpp). Smaller: more knots; events are the same to their tolerance.
  double step_accuracy = 0.03;
};

struct CaseDefinition;

/// One parameter of `analysis.sensitivities` (SENSITIVITIES.md): the case at the points of a
/// finite-difference stencil in the parameter, built by the study layer from the config with the
/// parameter changed. dX/dtheta = sum_k weight_k X(point_k) for any X of the assembled modal system.
struct SensitivityParameter {
  std::string key;      ///< config key path (wing.GJ)
  std::string units;    ///< its units as written in configs ("" when not known)
  double value = 0.0;   ///< theta [config units]
  double step = 0.0;    ///< h [config units]
  struct Point {
    double offset;   ///< theta_k - theta [config units]: +-h (central) or 0, h, 2h (forward)
    double weight;   ///< stencil weight [1/config units]
    std::shared_ptr<const CaseDefinition> definition;  ///< null: the case itself (offset 0)
  };
  std::vector<Point> stencil;
  /// theta is the level of the blowing schedule (wing.blowing.cmu of constant_cmu,
  /// wing.blowing.cmu_mach2 of constant_pressure_ratio): C_mu of every strip is proportional to it,
  /// and dT/dtheta at a fixed airspeed is formed exactly (forward mode, FlightRate::blowing_level)
  /// instead of from the stencil, whose difference of whole systems loses eps |T| / h to
  /// rounding against an aerodynamic change that can be 1e-6 of T.
  bool blowing_level = false;
  bool central() const { return stencil.size() == 2; }
};

struct CaseDefinition {
  UnitSystem units = UnitSystem::US;
  structure::Support support = structure::Support::Cantilever;
  structure::WingProperties wing{};            ///< cantilever and aircraft
  structure::SectionProperties section{};      ///< section model
  std::optional<structure::FuselageProperties> fuselage;  ///< aircraft
  std::optional<aero::TailProperties> tail;     ///< aircraft, optional
  aero::Airfoil airfoil;
  aero::Blowing blowing;
  double structural_damping = 0.0;  ///< zeta_s, fraction of critical
  FlightCondition flight{};
  AeroOptions aero;
  int elastic_modes = 3;
  StructuralDampingModel damping_model = StructuralDampingModel::Threshold;
  SolverKind solver = SolverKind::Reduced;
  TrackingOptions tracking;
  /// analysis.sensitivities: derivatives of every event with respect to these (may be empty).
  std::vector<SensitivityParameter> sensitivities;
};

}  // namespace ccflutter::stability
