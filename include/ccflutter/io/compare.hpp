#pragma once
// Compare two result files for CI regression checks, by physical quantity (DESIGN.md §3
// `ccflutter compare`): cases matched by id, modes by label.
//
// Compared per case: status and units (a change skips the rest of the case), swept parameter
// texts, missing / extra modes, crossings per (mode, kind) in order (a count mismatch is a
// difference; velocity, frequency and at_sweep_start compared), min_damping per mode (damping,
// velocity, required_structural_damping), and the damping and frequency curves pointwise. When
// the velocity grids differ, B's curves are interpolated linearly onto A's velocities (A's
// points outside B's range are skipped) and a note says so.

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "ccflutter/io/result_file.hpp"

namespace ccflutter::io {

struct CompareOptions {
  /// A pair differs when |a - b| > atol + rtol * |b|; rtol = atol = 0 means bit-equal.
  double rtol = 1e-6;  ///< relative tolerance
  double atol = 1e-9;  ///< absolute tolerance, in the units of each quantity
};

/// One difference. Numeric ones carry a, b, |a - b|; others (missing case, status change) `detail`.
struct Difference {
  std::string case_id;
  std::string mode;      ///< mode label ("" for case-level rows)
  std::string quantity;  ///< "damping", "flutter_onset[0].velocity", "status", "case", ...
  double velocity = std::numeric_limits<double>::quiet_NaN();  ///< where (A's value), NaN if n/a
  double a = std::numeric_limits<double>::quiet_NaN();
  double b = std::numeric_limits<double>::quiet_NaN();
  double abs_diff = std::numeric_limits<double>::quiet_NaN();
  std::string detail;  ///< "missing in B", "ok -> failed", ...
};

struct Comparison {
  std::vector<Difference> differences;
  std::vector<std::string> notes;  ///< how the comparison was done where it matters
  bool equal = true;               ///< no differences
};

/// Whether a and b differ under `options` (NaN equals NaN; infinities equal themselves).
bool values_differ(double a, double b, const CompareOptions& options);

/// Compare B against A (the reference is A's grid; rtol scales |b|).
Comparison compare_results(const ResultFile& a, const ResultFile& b,
                           const CompareOptions& options = {});

/// The notes, a table of at most `max_rows` differences ("... and N more"), and a last line
/// "equal within rtol=.., atol=.." or "N differences".
std::string format_comparison(const Comparison& comparison, const CompareOptions& options,
                              std::size_t max_rows = 50);

}  // namespace ccflutter::io
