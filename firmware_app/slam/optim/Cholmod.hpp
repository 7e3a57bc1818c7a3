#pragma once
// A sparse symmetric positive definite matrix factorised by CHOLMOD (SuiteSparse), RAII: the
// CHOLMOD common, the factor of one sparsity pattern (the symbolic analysis, i.e. the
// fill-reducing ordering, is redone only when the pattern changes, so an iterative solver pays
// for it once) and the numeric factor; solves and the log-determinant from the factor's diagonal
// (2 sum log L_jj, or sum log D_j for LDL'), which never overflows where det() would.
// Used by the bundle adjuster for the reduced camera system and by the weighted pose graph.
// Matrices are Eigen compressed column-major with int indices; only the UPPER triangle (and the
// diagonal) is read: entries below the diagonal are ignored (CHOLMOD stype = 1).
// Not thread-safe: one instance per thread. Allocates (CHOLMOD's workspace) on analyse/factorise.
// Movable; a moved-from instance may only be destroyed or assigned to.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <memory>

namespace explorb::slam {

using SparseMatrixd = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

class CholmodFactor {
 public:
  CholmodFactor();
  ~CholmodFactor();
  CholmodFactor(CholmodFactor&&) noexcept;
  CholmodFactor& operator=(CholmodFactor&&) noexcept;
  CholmodFactor(const CholmodFactor&) = delete;
  CholmodFactor& operator=(const CholmodFactor&) = delete;

  // The symbolic analysis of A's pattern (upper triangle). False on a CHOLMOD error.
  bool analyze(const SparseMatrixd& A);
  // The numeric factorisation of A, analysing first if A's pattern is not the analysed one
  // (compared entry by entry). False if A is not (numerically) positive definite: then no solve.
  bool factorize(const SparseMatrixd& A);
  // x = A^-1 b with the last successful factorisation. False if there is none.
  bool solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) const;
  // log det A from the last successful factorisation (NaN if there is none).
  [[nodiscard]] double logDeterminant() const;

  [[nodiscard]] bool factorized() const noexcept;
  [[nodiscard]] int rows() const noexcept;
  [[nodiscard]] int analyses() const noexcept;  // symbolic analyses done so far (reuse check)

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace explorb::slam
