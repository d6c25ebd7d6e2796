#pragma once
// Optimal assignment (Hungarian / Kuhn-Munkres, shortest augmenting paths with potentials).

#include <vector>

#include <Eigen/Dense>

namespace ccflutter::stability {

/// For a rows x cols cost matrix with rows <= cols, the column assigned to each row that
/// minimises the total cost (each column used at most once).
std::vector<int> solve_assignment(const Eigen::MatrixXd& cost);

}  // namespace ccflutter::stability
