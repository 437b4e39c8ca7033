// BandSystem: the Newton system H dq = -g over the free DOFs of the wire, assembled from
// residual terms r(q) (energy 1/2 |r|^2, Gauss-Newton Hessian J^T J), and solved by one of the
// solvers of linear_solver.h (LAPACK's band Cholesky by default).
//
// DOF layout: node i owns 4i..4i+2 (position), edge i owns 4i+3 (twist). A residual touches
// at most nodes i-1..i+1 and edges i-1, i (11 DOFs): a half-bandwidth of 10. DOFs >= num_free are
// Dirichlet: their gradient is collected apart (it is the reaction force at the base).
// Storage is sized once for the largest wire; Reset/Add/Solve never allocate.
#pragma once

#include <array>
#include <memory>
#include <vector>

#include "sim_core/physics/linear_solver.h"

namespace gw::sim {

class BandSystem {
 public:
  static constexpr int kHalfBandwidth = 10;
  static constexpr int kMaxResidualDofs = 11;
  static constexpr int kMaxResidualRows = 5;

  explicit BandSystem(int max_dofs, LinearSolverKind solver = LinearSolverKind::kLapackBand);

  // Starts a new system over num_free free DOFs and num_total DOFs in all.
  void Reset(int num_free, int num_total);
  // Adds 1/2 |r|^2 with r in R^rows, J (rows x k, row-major) over the DOF indices `dofs`.
  void AddResidual(int rows, int k, const int* dofs, const double* jacobian,
                   const double* residual);
  // Adds energy only (line search): 1/2 |r|^2.
  void AddEnergy(double half_squared_norm) { energy_ += half_squared_norm; }
  // Adds a diagonal Hessian entry h and gradient g at DOF d (inertia-like terms).
  void AddDiagonal(int d, double h, double g, double energy);
  // Adds a 3x3 block (row-major, symmetric) and gradient for node position DOFs at 4*node.
  void AddNodeBlock(int node, const double* h3x3, const double* g3, double energy);
  // Adds a spring-like Hessian K (3x3, symmetric, row-major) between the positions of nodes
  // a and a+1: +K on both diagonal blocks, -K off the diagonal. Hessian only.
  void AddEdgeBlock(int a, const double* k3x3);
  // Copies the Hessian (not gradient / energy) of another system with the same layout.
  void CopyHessianFrom(const BandSystem& other);

  // Solves H dq = -g; a failed factorisation (not positive definite) is retried with a
  // growing diagonal shift. Returns false if even that fails.
  bool Solve(std::vector<double>* dq);

  double energy() const { return energy_; }
  const std::vector<double>& gradient() const { return gradient_; }  // full DOF range
  int num_free() const { return num_free_; }

 private:
  double& Band(int row, int col) { return band_[(row - col) + col * (kHalfBandwidth + 1)]; }
  template <int Rows, int K>
  void AddResidualFixed(const int* dofs, const double* jacobian, const double* residual);
  int max_dofs_;
  int num_free_ = 0;
  std::vector<double> band_;     // LAPACK 'L' band storage, (kd+1) x num_free
  std::vector<double> shifted_;  // the band with a diagonal shift, for retries
  std::vector<double> rhs_;
  std::unique_ptr<LinearSolver> solver_;
  std::vector<double> gradient_;
  double energy_ = 0;
};

}  // namespace gw::sim
