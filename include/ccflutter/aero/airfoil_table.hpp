#pragma once
// CC airfoil data: slopes against Mach and C_mu (optionally alpha), MODEL.md §2 and §6.
// Tables store lift_slope and moment_slope = dCm_c/4/dalpha, never x_ac (singular where the lift
// slope is zero). The YAML file format is read by the study layer; this is the data and lookup.

#include <memory>
#include <optional>
#include <string_view>
#include <string>
#include <vector>

#include "ccflutter/core/dual.hpp"

namespace ccflutter::aero {

enum class Interpolation { Bilinear, Monotone };  ///< Monotone: tensor-product PCHIP
enum class Extrapolation { Error, Clamp };

struct AirfoilTable {
  std::string name;  ///< airfoil_table
  std::string description;
  std::string source;         ///< how the numbers were made
  std::vector<double> alpha;  ///< [deg], strictly increasing; size 1 for a table at one alpha
  std::vector<double> mach;   ///< strictly increasing
  std::vector<double> cmu;    ///< strictly increasing
  /// Flattened [alpha][mach][cmu] (cmu fastest) [per rad].
  std::vector<double> lift_slope;
  std::vector<double> moment_slope;
  Interpolation interpolation = Interpolation::Bilinear;
  Extrapolation extrapolation = Extrapolation::Error;

  /// Problems with the grids and columns (empty when usable), one sentence each.
  std::vector<std::string> problems() const;
};

/// Slopes at one operating point [per rad]; S = Dual: with their derivatives along a Dual Mach and
/// C_mu (the interpolant's: one-sided, from the cell above, on a grid line; zero where clamped).
template <class S>
struct AirfoilPointT {
  S lift_slope;
  S moment_slope;
  bool clamped = false;  ///< the point lay outside the grid and was clamped to it
};
using AirfoilPoint = AirfoilPointT<double>;

/// Interpolated slopes; outside the grid throws ccflutter::Error unless the table clamps.
/// A one-alpha table answers only at its alpha (within 1e-9 deg, never clamped); several alphas
/// are interpolated linearly. Only the shapes are checked here: run problems() once on loading.
AirfoilPoint lookup(const AirfoilTable& table, double mach, double cmu, double alpha_deg);
AirfoilPointT<Dual> lookup(const AirfoilTable& table, Dual mach, Dual cmu, double alpha_deg);

/// A wing's airfoil: a shared table, or constant slopes.
struct Airfoil {
  std::shared_ptr<const AirfoilTable> table;         ///< null for a constant airfoil
  double lift_slope = 2.0 * 3.14159265358979323846;  ///< constant airfoil [per rad]
  double moment_slope = 0.0;                         ///< constant airfoil [per rad]

  AirfoilPoint at(double mach, double cmu, double alpha_deg) const;
  AirfoilPointT<Dual> at(Dual mach, Dual cmu, double alpha_deg) const;
};

/// x_ac [chords aft of the LE] of a point: 1/4 - moment_slope/lift_slope; NaN where lift_slope = 0.
double aero_center(const AirfoilPoint& p);

/// A table as compact bytes (the parsed-table cache, docs/CONFIG.md): every field, doubles by
/// their bits (decode gives the identical table).
std::string encode_table(const AirfoilTable& table);
/// The table of encode_table's bytes; nullopt for anything else (wrong magic or version, another
/// byte order, inconsistent lengths, trailing bytes). Never throws on bad bytes, never reads past
/// them, never allocates more than they hold.
std::optional<AirfoilTable> decode_table(std::string_view bytes);

}  // namespace ccflutter::aero
