#include "sim_core/physics/linear_solver.h"

#include <Eigen/CholmodSupport>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <cstring>
#include <vector>

extern "C" {
void dpbtrf_(const char* uplo, const int* n, const int* kd, double* ab, const int* ldab, int* info);
void dpbtrs_(const char* uplo, const int* n, const int* kd, const int* nrhs, const double* ab,
             const int* ldab, double* b, const int* ldb, int* info);
}

namespace gw::sim {
namespace {

class LapackBandSolver : public LinearSolver {
 public:
  LapackBandSolver(int max_n, int kd) : factor_(static_cast<size_t>(kd + 1) * max_n) {}
  const char* name() const override { return "lapack_band"; }
  bool Solve(int n, int kd, const double* band, const double* rhs, double* x) override {
    const int ldab = kd + 1, one = 1;
    std::memcpy(factor_.data(), band, sizeof(double) * ldab * n);
    int info = 0;
    dpbtrf_("L", &n, &kd, factor_.data(), &ldab, &info);
    if (info != 0) return false;
    std::memcpy(x, rhs, sizeof(double) * n);
    dpbtrs_("L", &n, &kd, &one, factor_.data(), &ldab, x, &n, &info);
    return info == 0;
  }

 private:
  std::vector<double> factor_;
};

// An LDL^T factorisation succeeds on an indefinite matrix too (D then has pivots <= 0), so the
// sparse solvers check D to keep the contract of Solve: false unless A is positive definite,
// as dpbtrf (a Cholesky) reports it.
// (Eigen's vectorD() returns a copy, an allocation per solve: the subclasses read D in place.)
class EigenLdlt : public Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower,
                                               Eigen::NaturalOrdering<int>> {
 public:
  bool PivotsPositive() const { return this->m_diag.size() > 0 && this->m_diag.minCoeff() > 0; }
};

// CHOLMOD's simplicial LDL^T keeps D on the diagonal of its factor, the first entry of each
// column; Eigen's wrapper keeps the factor protected, so this subclass reads it.
class CholmodLdlt : public Eigen::CholmodSimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower> {
 public:
  bool PivotsPositive() const {
    const cholmod_factor* f = this->m_cholmodFactor;
    if (f == nullptr || f->is_super || f->is_ll || f->itype != CHOLMOD_INT) return false;
    const auto* column_start = static_cast<const int*>(f->p);
    const auto* values = static_cast<const double*>(f->x);
    for (size_t j = 0; j < f->n; ++j) {
      if (!(values[column_start[j]] > 0)) return false;
    }
    return true;
  }
};

// Both sparse solvers: the lower triangle of the band as a compressed matrix whose pattern is
// built (and analysed) once per size; later calls only copy values and factorise.
template <class Factorisation>
class SparseBandSolver : public LinearSolver {
 public:
  explicit SparseBandSolver(const char* name) : name_(name) {}
  const char* name() const override { return name_; }
  bool Solve(int n, int kd, const double* band, const double* rhs, double* x) override {
    if (n != n_ || kd != kd_) Analyse(n, kd);
    double* values = matrix_.valuePtr();
    int k = 0;
    for (int col = 0; col < n; ++col) {
      for (int row = col; row <= std::min(n - 1, col + kd); ++row) {
        values[k++] = band[(row - col) + col * (kd + 1)];
      }
    }
    solver_.factorize(matrix_);
    if (solver_.info() != Eigen::Success || !solver_.PivotsPositive()) return false;
    Eigen::Map<Eigen::VectorXd>(x, n) = solver_.solve(Eigen::Map<const Eigen::VectorXd>(rhs, n));
    return solver_.info() == Eigen::Success;
  }

 private:
  void Analyse(int n, int kd) {
    n_ = n;
    kd_ = kd;
    std::vector<Eigen::Triplet<double>> entries;
    for (int col = 0; col < n; ++col) {
      for (int row = col; row <= std::min(n - 1, col + kd); ++row)
        entries.emplace_back(row, col, 1.0);
    }
    matrix_.resize(n, n);
    matrix_.setFromTriplets(entries.begin(), entries.end());
    matrix_.makeCompressed();
    solver_.analyzePattern(matrix_);
  }

  const char* name_;
  int n_ = -1, kd_ = -1;
  Eigen::SparseMatrix<double> matrix_;
  Factorisation solver_;
};

}  // namespace

std::unique_ptr<LinearSolver> MakeLinearSolver(LinearSolverKind kind, int max_n, int kd) {
  switch (kind) {
    case LinearSolverKind::kLapackBand:
      return std::make_unique<LapackBandSolver>(max_n, kd);
    case LinearSolverKind::kEigenLdlt:
      return std::make_unique<SparseBandSolver<EigenLdlt>>("eigen_ldlt");
    case LinearSolverKind::kCholmod:
      return std::make_unique<SparseBandSolver<CholmodLdlt>>("cholmod");
  }
  return nullptr;
}

}  // namespace gw::sim
