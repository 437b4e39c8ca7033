#include "sim_core/physics/band_system.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

// GCC 12 reports a false -Wmaybe-uninitialized inside Eigen's AVX-512 kernels for the fixed
// 5 x 11 products below (-march=native on AVX-512 machines); the values are all written.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <Eigen/Core>
#pragma GCC diagnostic pop

namespace gw::sim {

BandSystem::BandSystem(int max_dofs, LinearSolverKind solver)
    : max_dofs_(max_dofs),
      band_(static_cast<size_t>(kHalfBandwidth + 1) * max_dofs, 0.0),
      shifted_(band_.size(), 0.0),
      rhs_(max_dofs, 0.0),
      solver_(MakeLinearSolver(solver, max_dofs, kHalfBandwidth)),
      gradient_(max_dofs, 0.0) {}

void BandSystem::Reset(int num_free, int num_total) {
  if (num_total > max_dofs_ || num_free > num_total || num_free < 0) {
    throw std::logic_error("BandSystem::Reset: " + std::to_string(num_free) + " free of " +
                           std::to_string(num_total) + " DOFs, sized for " +
                           std::to_string(max_dofs_));
  }
  num_free_ = num_free;
  std::fill(band_.begin(), band_.begin() + (kHalfBandwidth + 1) * num_free, 0.0);
  std::fill(gradient_.begin(), gradient_.begin() + num_total, 0.0);
  energy_ = 0;
}

// The vertex (5 x 11) and stretch (1 x 6) residuals, with fixed sizes so Eigen vectorises
// J^T J; they are nearly all of the assembly time.
template <int Rows, int K>
void BandSystem::AddResidualFixed(const int* dofs, const double* J, const double* r) {
  using JMat = Eigen::Matrix<double, Rows, K, Eigen::RowMajor>;
  const Eigen::Map<const JMat> jac(J);
  const Eigen::Map<const Eigen::Matrix<double, Rows, 1>> res(r);
  energy_ += 0.5 * res.squaredNorm();
  const Eigen::Matrix<double, K, 1> g = jac.transpose() * res;
  // Coefficient-wise: Eigen sends a fixed 11 x 5 x 11 product (27 > its threshold of 20) to its
  // general matrix kernel, whose packing cost 14 % of sim_bench's time (perf), more than the
  // arithmetic.
  const Eigen::Matrix<double, K, K> h = jac.transpose().lazyProduct(jac);
  for (int c = 0; c < K; ++c) gradient_[dofs[c]] += g[c];
  // Consecutive free DOFs (a vertex residual away from the base): one dense block, whose
  // lower triangle is column c's entries c..K-1 of the band, contiguous in memory.
  bool consecutive = dofs[K - 1] < num_free_;
  for (int c = 1; c < K && consecutive; ++c) consecutive = dofs[c] == dofs[0] + c;
  if (consecutive) {
    double* column = &Band(dofs[0], dofs[0]);
    for (int c = 0; c < K; ++c, column += kHalfBandwidth + 1) {
      for (int e = c; e < K; ++e) column[e - c] += h(e, c);
    }
    return;
  }
  for (int c = 0; c < K; ++c) {
    const int dc = dofs[c];
    if (dc >= num_free_) continue;
    for (int e = 0; e < K; ++e) {
      const int de = dofs[e];
      if (de >= num_free_ || de < dc) continue;
      Band(de, dc) += h(e, c);
    }
  }
}

void BandSystem::AddResidual(int rows, int k, const int* dofs, const double* J, const double* r) {
  if (rows == 5 && k == 11) return AddResidualFixed<5, 11>(dofs, J, r);
  if (rows == 1 && k == 6) return AddResidualFixed<1, 6>(dofs, J, r);
  for (int a = 0; a < rows; ++a) energy_ += 0.5 * r[a] * r[a];
  for (int c = 0; c < k; ++c) {
    double g = 0;
    for (int a = 0; a < rows; ++a) g += J[a * k + c] * r[a];
    gradient_[dofs[c]] += g;
  }
  for (int c = 0; c < k; ++c) {
    const int dc = dofs[c];
    if (dc >= num_free_) continue;
    for (int e = 0; e < k; ++e) {
      const int de = dofs[e];
      if (de >= num_free_ || de < dc) continue;  // lower triangle: row de >= col dc
      double h = 0;
      for (int a = 0; a < rows; ++a) h += J[a * k + c] * J[a * k + e];
      Band(de, dc) += h;
    }
  }
}

void BandSystem::AddDiagonal(int d, double h, double g, double energy) {
  energy_ += energy;
  gradient_[d] += g;
  if (d < num_free_) Band(d, d) += h;
}

void BandSystem::AddNodeBlock(int node, const double* h, const double* g, double energy) {
  energy_ += energy;
  const int base = 4 * node;
  for (int a = 0; a < 3; ++a) gradient_[base + a] += g[a];
  if (base >= num_free_) return;
  for (int c = 0; c < 3; ++c) {
    for (int r = c; r < 3; ++r) Band(base + r, base + c) += h[r * 3 + c];
  }
}

void BandSystem::AddEdgeBlock(int a, const double* k) {
  const int ra = 4 * a, rb = 4 * (a + 1);
  for (int c = 0; c < 3; ++c) {
    for (int r = 0; r < 3; ++r) {
      if (ra + c < num_free_ && ra + r < num_free_ && r >= c) Band(ra + r, ra + c) += k[r * 3 + c];
      if (rb + c < num_free_ && rb + r < num_free_ && r >= c) Band(rb + r, rb + c) += k[r * 3 + c];
      if (rb + r < num_free_ && ra + c < num_free_) Band(rb + r, ra + c) -= k[r * 3 + c];
    }
  }
}

void BandSystem::CopyHessianFrom(const BandSystem& other) {
  std::copy(other.band_.begin(), other.band_.begin() + (kHalfBandwidth + 1) * num_free_,
            band_.begin());
}

bool BandSystem::Solve(std::vector<double>* dq) {
  const int n = num_free_, ldab = kHalfBandwidth + 1;
  if (n == 0) return true;
  for (int i = 0; i < n; ++i) rhs_[i] = -gradient_[i];
  double max_diag = 0;
  for (int i = 0; i < n; ++i) max_diag = std::max(max_diag, band_[i * ldab]);
  for (int attempt = 0; attempt < 6; ++attempt) {
    const double* matrix = band_.data();
    if (attempt > 0) {
      // Not positive definite (a Gauss-Newton Hessian can only lose definiteness to
      // round-off): retry with a growing diagonal shift, a Levenberg-Marquardt step.
      std::memcpy(shifted_.data(), band_.data(), sizeof(double) * ldab * n);
      const double shift = max_diag * std::pow(10.0, -10 + 2 * attempt);
      for (int i = 0; i < n; ++i) shifted_[i * ldab] += shift;
      matrix = shifted_.data();
    }
    if (solver_->Solve(n, kHalfBandwidth, matrix, rhs_.data(), dq->data())) return true;
  }
  return false;
}

}  // namespace gw::sim
