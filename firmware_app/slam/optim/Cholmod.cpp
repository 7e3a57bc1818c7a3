#include "firmware_app/slam/optim/Cholmod.hpp"

#include <cholmod.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace explorb::slam {

struct CholmodFactor::Impl {
  cholmod_common common{};
  cholmod_factor* factor{nullptr};
  std::vector<int> outer, inner;  // the analysed pattern
  int n{0};
  int analyses{0};
  bool ok{false};  // the numeric factor is valid

  Impl() {
    cholmod_start(&common);
    common.print = 0;  // "not positive definite" is an answer here, not something to print
    // Simplicial: the supernodal factorisation runs OpenMP regions with a fixed 4 threads
    // (CHOLMOD_OMP_NUM_THREADS, which omp_set_num_threads does not override), so it would start
    // threads on the calling worker after start-up (SPEC section 3 forbids that) and compete with
    // tracking for the two cores. BA's reduced camera systems and pose graphs are sparse enough.
    common.supernodal = CHOLMOD_SIMPLICIAL;
  }
  ~Impl() {
    if (factor != nullptr) cholmod_free_factor(&factor, &common);
    cholmod_finish(&common);
  }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  // A view of A (no copy) as a CHOLMOD symmetric matrix, upper triangle.
  static cholmod_sparse view(const SparseMatrixd& A) {
    cholmod_sparse s{};
    s.nrow = static_cast<size_t>(A.rows());
    s.ncol = static_cast<size_t>(A.cols());
    s.nzmax = static_cast<size_t>(A.nonZeros());
    s.p = const_cast<int*>(A.outerIndexPtr());
    s.i = const_cast<int*>(A.innerIndexPtr());
    s.nz = nullptr;
    s.x = const_cast<double*>(A.valuePtr());
    s.z = nullptr;
    s.stype = 1;
    s.itype = CHOLMOD_INT;
    s.xtype = CHOLMOD_REAL;
    s.dtype = CHOLMOD_DOUBLE;
    s.sorted = 1;
    s.packed = 1;
    return s;
  }

  bool samePattern(const SparseMatrixd& A) const {
    if (factor == nullptr || A.rows() != n) return false;
    const auto nnz = static_cast<size_t>(A.nonZeros());
    return nnz == inner.size() && std::equal(outer.begin(), outer.end(), A.outerIndexPtr()) &&
           std::equal(inner.begin(), inner.end(), A.innerIndexPtr());
  }

  // Visits the diagonal of the (simplicial) factor: L_jj (LL') or D_j (LDL').
  template <typename F>
  void forEachDiagonal(F&& f) const {
    const auto* x = static_cast<const double*>(factor->x);
    const auto* p = static_cast<const int*>(factor->p);
    for (int j = 0; j < n; ++j) f(x[p[j]]);
  }
};

CholmodFactor::CholmodFactor() : impl_(std::make_unique<Impl>()) {}
CholmodFactor::~CholmodFactor() = default;
CholmodFactor::CholmodFactor(CholmodFactor&&) noexcept = default;
CholmodFactor& CholmodFactor::operator=(CholmodFactor&&) noexcept = default;

bool CholmodFactor::analyze(const SparseMatrixd& A) {
  Impl& m = *impl_;
  m.ok = false;
  if (A.rows() != A.cols() || !A.isCompressed()) return false;
  if (m.factor != nullptr) cholmod_free_factor(&m.factor, &m.common);
  cholmod_sparse s = Impl::view(A);
  m.factor = cholmod_analyze(&s, &m.common);
  if (m.factor == nullptr || m.common.status < CHOLMOD_OK) {
    if (m.factor != nullptr) cholmod_free_factor(&m.factor, &m.common);
    m.n = 0;
    return false;
  }
  m.n = static_cast<int>(A.rows());
  m.outer.assign(A.outerIndexPtr(), A.outerIndexPtr() + A.cols() + 1);
  m.inner.assign(A.innerIndexPtr(), A.innerIndexPtr() + A.nonZeros());
  ++m.analyses;
  return true;
}

bool CholmodFactor::factorize(const SparseMatrixd& A) {
  Impl& m = *impl_;
  m.ok = false;
  if (!A.isCompressed()) return false;
  if (!m.samePattern(A) && !analyze(A)) return false;
  cholmod_sparse s = Impl::view(A);
  const int rc = cholmod_factorize(&s, m.factor, &m.common);
  if (rc == 0 || m.common.status != CHOLMOD_OK || m.factor->minor < m.factor->n) return false;
  // LDL' does not stop at a negative pivot: require a positive diagonal for "positive definite".
  bool positive = true;
  m.forEachDiagonal([&](double d) { positive = positive && d > 0 && std::isfinite(d); });
  m.ok = positive;
  return m.ok;
}

bool CholmodFactor::solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) const {
  Impl& m = *impl_;
  if (!m.ok || b.size() != m.n) return false;
  cholmod_dense B{};
  B.nrow = static_cast<size_t>(m.n);
  B.ncol = 1;
  B.nzmax = B.nrow;
  B.d = B.nrow;
  B.x = const_cast<double*>(b.data());
  B.z = nullptr;
  B.xtype = CHOLMOD_REAL;
  B.dtype = CHOLMOD_DOUBLE;
  cholmod_dense* X = cholmod_solve(CHOLMOD_A, m.factor, &B, &m.common);
  if (X == nullptr) return false;
  x = Eigen::Map<const Eigen::VectorXd>(static_cast<const double*>(X->x), m.n);
  cholmod_free_dense(&X, &m.common);
  return true;
}

double CholmodFactor::logDeterminant() const {
  const Impl& m = *impl_;
  if (!m.ok) return std::numeric_limits<double>::quiet_NaN();
  double sum = 0;
  m.forEachDiagonal([&](double d) { sum += std::log(d); });
  // LL': det A = prod L_jj^2; LDL' (simplicial only): det A = prod D_j.
  return m.factor->is_ll ? 2 * sum : sum;
}

bool CholmodFactor::factorized() const noexcept { return impl_->ok; }
int CholmodFactor::rows() const noexcept { return impl_->n; }
int CholmodFactor::analyses() const noexcept { return impl_->analyses; }

}  // namespace explorb::slam
