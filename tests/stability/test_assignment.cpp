// The optimal assignment of mode tracking (stability/assignment.hpp) against brute force over all
// permutations, with ties, and its refusal of non-finite costs (which made it loop forever).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

#include "ccflutter/core/error.hpp"
#include "ccflutter/stability/assignment.hpp"

using ccflutter::stability::solve_assignment;

namespace test_assignment {

namespace {

double total(const Eigen::MatrixXd& cost, const std::vector<int>& columns) {
  double sum = 0;
  for (std::size_t i = 0; i < columns.size(); ++i) sum += cost(static_cast<Eigen::Index>(i), columns[i]);
  return sum;
}

/// The least total cost over every injective map of rows to columns.
double brute_force(const Eigen::MatrixXd& cost) {
  const int rows = static_cast<int>(cost.rows()), cols = static_cast<int>(cost.cols());
  std::vector<int> perm(cols);
  std::iota(perm.begin(), perm.end(), 0);
  double best = std::numeric_limits<double>::infinity();
  do {
    best = std::min(best, total(cost, std::vector<int>(perm.begin(), perm.begin() + rows)));
  } while (std::next_permutation(perm.begin(), perm.end()));
  return best;
}

void check_valid(const std::vector<int>& columns, int cols) {
  std::vector<int> seen;
  for (int c : columns) {
    REQUIRE(c >= 0);
    REQUIRE(c < cols);
    seen.push_back(c);
  }
  std::sort(seen.begin(), seen.end());
  CHECK(std::adjacent_find(seen.begin(), seen.end()) == seen.end());  // each column once
}

}  // namespace

TEST_CASE("assignment equals brute force on random square and rectangular costs, sizes 1-8",
          "[stability][assignment]") {
  std::mt19937 rng(20261215);
  std::uniform_real_distribution<double> uniform(0.0, 10.0);
  std::uniform_int_distribution<int> small(0, 3);  // many ties
  for (int rows = 1; rows <= 8; ++rows)
    for (int extra = 0; extra <= (rows <= 6 ? 2 : 0); ++extra)
      for (int trial = 0; trial < 6; ++trial) {
        const int cols = rows + extra;
        Eigen::MatrixXd cost(rows, cols);
        for (int i = 0; i < rows; ++i)
          for (int j = 0; j < cols; ++j)
            cost(i, j) = trial % 2 == 0 ? uniform(rng) : static_cast<double>(small(rng));
        const auto columns = solve_assignment(cost);
        INFO("rows " << rows << " cols " << cols << " trial " << trial << "\n" << cost);
        REQUIRE(static_cast<int>(columns.size()) == rows);
        check_valid(columns, cols);
        CHECK(total(cost, columns) == Approx(brute_force(cost)).margin(1e-12));
      }
}

TEST_CASE("assignment with all costs equal, and a dominant diagonal", "[stability][assignment]") {
  const Eigen::MatrixXd ties = Eigen::MatrixXd::Constant(5, 5, 1.0);
  check_valid(solve_assignment(ties), 5);
  Eigen::MatrixXd diagonal = Eigen::MatrixXd::Constant(4, 6, 5.0);
  for (int i = 0; i < 4; ++i) diagonal(i, 3 - i) = 0.0;
  const auto columns = solve_assignment(diagonal);
  for (int i = 0; i < 4; ++i) CHECK(columns[i] == 3 - i);
}

TEST_CASE("assignment refuses non-finite costs and more rows than columns", "[stability][assignment]") {
  Eigen::MatrixXd cost = Eigen::MatrixXd::Ones(3, 3);
  cost(1, 2) = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(solve_assignment(cost), ccflutter::NumericalError);
  cost(1, 2) = std::numeric_limits<double>::infinity();
  CHECK_THROWS_AS(solve_assignment(cost), ccflutter::NumericalError);
  CHECK_THROWS_AS(solve_assignment(Eigen::MatrixXd::Ones(3, 2)), ccflutter::Error);
}

}  // namespace test_assignment
