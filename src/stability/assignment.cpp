#include "ccflutter/stability/assignment.hpp"

#include <cmath>
#include <limits>

#include "ccflutter/core/error.hpp"

namespace ccflutter::stability {

// O(rows^2 cols) Hungarian algorithm with row/column potentials (e-maxx formulation, 1-based).
std::vector<int> solve_assignment(const Eigen::MatrixXd& cost) {
  const int n = static_cast<int>(cost.rows()), m = static_cast<int>(cost.cols());
  if (n > m) throw Error("solve_assignment: more rows than columns");
  // Non-finite costs (overflowed roots) would make the potentials NaN and the augmenting-path
  // search below never end: refuse them.
  if (!cost.allFinite())
    throw NumericalError("mode tracking: non-finite assignment costs (the roots overflowed)");
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> u(n + 1, 0.0), v(m + 1, 0.0);
  std::vector<int> match(m + 1, 0), way(m + 1, 0);  // match[j]: row assigned to column j
  for (int i = 1; i <= n; ++i) {
    match[0] = i;
    int j0 = 0;
    std::vector<double> minv(m + 1, inf);
    std::vector<char> used(m + 1, 0);
    // Each pass marks one more column used, so a row is placed in at most m + 1 passes.
    for (int pass = 0;; ++pass) {
      if (pass > m) throw NumericalError("solve_assignment: no augmenting path (internal error)");
      used[j0] = 1;
      const int i0 = match[j0];
      double delta = inf;
      int j1 = 0;
      for (int j = 1; j <= m; ++j) {
        if (used[j]) continue;
        const double cur = cost(i0 - 1, j - 1) - u[i0] - v[j];
        if (cur < minv[j]) {
          minv[j] = cur;
          way[j] = j0;
        }
        if (minv[j] < delta) {
          delta = minv[j];
          j1 = j;
        }
      }
      if (j1 == 0 || !std::isfinite(delta))
        throw NumericalError("mode tracking: assignment costs too large to compare");
      for (int j = 0; j <= m; ++j) {
        if (used[j]) {
          u[match[j]] += delta;
          v[j] -= delta;
        } else {
          minv[j] -= delta;
        }
      }
      j0 = j1;
      if (match[j0] == 0) break;
    }
    for (int step = 0; j0 != 0; ++step) {  // back along the augmenting path (at most m columns)
      if (step > m) throw NumericalError("solve_assignment: broken augmenting path (internal error)");
      const int j1 = way[j0];
      match[j0] = match[j1];
      j0 = j1;
    }
  }
  std::vector<int> row_to_col(n, -1);
  for (int j = 1; j <= m; ++j)
    if (match[j] > 0) row_to_col[match[j] - 1] = j - 1;
  return row_to_col;
}

}  // namespace ccflutter::stability
