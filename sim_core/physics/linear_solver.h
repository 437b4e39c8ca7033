// Linear solvers for the Newton system of the wire: symmetric positive definite, handed over
// in LAPACK band storage ('L', (kd+1) x n, column-major).
//
//  - kLapackBand: dpbtrf/dpbtrs on the band directly (no pattern, no allocation);
//  - kEigenLdlt:  Eigen SimplicialLDLT with natural ordering (the band is already ideal);
//  - kCholmod:    CHOLMOD simplicial LDL^T through Eigen, for coupled systems that are not
//                 banded (a guidewire plus a catheter) once they exist.
// The sparse solvers analyse the pattern once per system size and reuse it. sim_bench
// measures all three on the liver model; the fastest is the default (see the closing note).
#pragma once

#include <memory>
#include <string>

namespace gw::sim {

enum class LinearSolverKind { kLapackBand, kEigenLdlt, kCholmod };

class LinearSolver {
 public:
  virtual ~LinearSolver() = default;
  virtual const char* name() const = 0;
  // Solves A x = rhs; false if A is not (numerically) positive definite.
  virtual bool Solve(int n, int kd, const double* band, const double* rhs, double* x) = 0;
};

std::unique_ptr<LinearSolver> MakeLinearSolver(LinearSolverKind kind, int max_n, int kd);

}  // namespace gw::sim
