// The three linear solvers of the Newton step against each other and against the residual, on
// banded SPD systems of the wire's shape (half-bandwidth 12, n up to 600) and of several
// sizes in a row (the sparse solvers re-analyse a new size and reuse the pattern of a known
// one); an indefinite matrix is refused by each.
#include "sim_core/physics/linear_solver.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <random>
#include <vector>

namespace gw::sim {
namespace {

// A random banded SPD matrix in LAPACK 'L' band storage ((kd + 1) x n, column-major) and its
// dense form: diagonally dominant, so positive definite.
void MakeBandSpd(int n, int kd, std::mt19937_64* rng, std::vector<double>* band,
                 Eigen::MatrixXd* dense) {
  std::uniform_real_distribution<double> u(-1, 1);
  dense->setZero(n, n);
  for (int j = 0; j < n; ++j) {
    for (int i = j + 1; i <= std::min(n - 1, j + kd); ++i) {
      (*dense)(i, j) = (*dense)(j, i) = u(*rng);
    }
  }
  for (int j = 0; j < n; ++j) (*dense)(j, j) = dense->row(j).cwiseAbs().sum() + 1.0 + u(*rng);
  band->assign(static_cast<size_t>((kd + 1) * n), 0.0);
  for (int j = 0; j < n; ++j) {
    for (int i = j; i <= std::min(n - 1, j + kd); ++i)
      (*band)[j * (kd + 1) + (i - j)] = (*dense)(i, j);
  }
}

TEST(LinearSolvers, AgreeWithEachOtherAndSolveTheSystem) {
  constexpr int kMaxN = 600, kKd = 12;
  std::vector<std::unique_ptr<LinearSolver>> solvers;
  for (LinearSolverKind kind :
       {LinearSolverKind::kLapackBand, LinearSolverKind::kEigenLdlt, LinearSolverKind::kCholmod}) {
    solvers.push_back(MakeLinearSolver(kind, kMaxN, kKd));
  }
  std::mt19937_64 rng(3);
  for (int n : {600, 37, 600, 120}) {
    std::vector<double> band;
    Eigen::MatrixXd a;
    MakeBandSpd(n, kKd, &rng, &band, &a);
    const Eigen::VectorXd rhs = Eigen::VectorXd::Random(n);
    std::vector<Eigen::VectorXd> x;
    for (auto& solver : solvers) {
      Eigen::VectorXd xi(n);
      ASSERT_TRUE(solver->Solve(n, kKd, band.data(), rhs.data(), xi.data()))
          << solver->name() << ", n = " << n;
      EXPECT_LT((a * xi - rhs).norm(), 1e-10 * rhs.norm() * a.norm())
          << solver->name() << ", n = " << n;
      x.push_back(xi);
    }
    for (size_t k = 1; k < x.size(); ++k) {
      EXPECT_LT((x[k] - x[0]).lpNorm<Eigen::Infinity>(), 1e-10 * x[0].lpNorm<Eigen::Infinity>())
          << solvers[k]->name() << " vs " << solvers[0]->name() << ", n = " << n;
    }
  }
}

TEST(LinearSolvers, RefuseAnIndefiniteMatrix) {
  constexpr int kN = 40, kKd = 12;
  std::mt19937_64 rng(4);
  std::vector<double> band;
  Eigen::MatrixXd a;
  MakeBandSpd(kN, kKd, &rng, &band, &a);
  band[20 * (kKd + 1)] = -1000.0;  // a negative diagonal entry: not positive definite
  const Eigen::VectorXd rhs = Eigen::VectorXd::Ones(kN);
  Eigen::VectorXd x(kN);
  for (LinearSolverKind kind :
       {LinearSolverKind::kLapackBand, LinearSolverKind::kEigenLdlt, LinearSolverKind::kCholmod}) {
    auto solver = MakeLinearSolver(kind, kN, kKd);
    EXPECT_FALSE(solver->Solve(kN, kKd, band.data(), rhs.data(), x.data())) << solver->name();
  }
}

}  // namespace
}  // namespace gw::sim
