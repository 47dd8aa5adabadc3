#include "granpile/linalg/single_supernodal.hpp"

#include <algorithm>
#include <cstddef>
#include <new>

// Single-precision BLAS and LAPACK (Fortran interface: each character argument has a hidden
// length).
extern "C" {
// NOLINTBEGIN(readability-identifier-naming): the libraries' names
void ssyrk_(const char* uplo, const char* trans, const int* n, const int* k, const float* alpha,
            const float* a, const int* lda, const float* beta, float* c, const int* ldc,
            std::size_t, std::size_t);
void sgemm_(const char* ta, const char* tb, const int* m, const int* n, const int* k,
            const float* alpha, const float* a, const int* lda, const float* b, const int* ldb,
            const float* beta, float* c, const int* ldc, std::size_t, std::size_t);
void spotrf_(const char* uplo, const int* n, float* a, const int* lda, int* info, std::size_t);
void strsm_(const char* side, const char* uplo, const char* ta, const char* diag, const int* m,
            const int* n, const float* alpha, const float* a, const int* lda, float* b,
            const int* ldb, std::size_t, std::size_t, std::size_t, std::size_t);
void strsv_(const char* uplo, const char* ta, const char* diag, const int* n, const float* a,
            const int* lda, float* x, const int* incx, std::size_t, std::size_t, std::size_t);
void sgemv_(const char* ta, const int* m, const int* n, const float* alpha, const float* a,
            const int* lda, const float* x, const int* incx, const float* beta, float* y,
            const int* incy, std::size_t);
// NOLINTEND(readability-identifier-naming)
}

namespace granpile {
namespace {

// A supernode's place in the factor (CHOLMOD's supernodal layout, int indices).
struct Supernode {
  int first, end;  // its columns
  int rowStart;    // its row list in s: [rowStart, rowStart + rowCount)
  int rowCount;
  std::size_t place;  // its block, rowCount x (end - first), column-major, in x
};

Supernode supernode(const cholmod_factor& f, std::size_t node) {
  const auto* super = static_cast<const int*>(f.super);
  const auto* pi = static_cast<const int*>(f.pi);
  const auto* px = static_cast<const int*>(f.px);
  return {super[node], super[node + 1], pi[node], pi[node + 1] - pi[node],
          static_cast<std::size_t>(px[node])};
}

}  // namespace

bool SingleSupernodalFactor::factorise(const cholmod_factor& symbolic, const int* columns,
                                       const int* rows, const double* values, const int* source,
                                       const std::atomic<bool>* stop) {
  const std::size_t nodes = symbolic.nsuper;
  const int n = static_cast<int>(symbolic.n);
  const auto* s = static_cast<const int*>(symbolic.s);
  symbolic_ = &symbolic;
  if (size_ != symbolic.xsize) {
    size_ = symbolic.xsize;
    x_.reset();  // before the new one is allocated
    x_.reset(new float[size_]);
  }
  superOf_.assign(static_cast<std::size_t>(n), 0);
  for (std::size_t node = 0; node < nodes; ++node) {
    const Supernode sn = supernode(symbolic, node);
    std::fill(superOf_.begin() + sn.first, superOf_.begin() + sn.end, static_cast<int>(node));
  }
  // Each supernode's list of the earlier ones that update it, and how far into its own row
  // list each earlier one has come (CHOLMOD's Head, Next and Lpos).
  std::vector<int> head(nodes, -1), next(nodes, -1), reached(nodes, 0);
  std::vector<int> rowPlace(static_cast<std::size_t>(n), 0);
  std::vector<float> update(std::max<std::size_t>(symbolic.maxcsize, 1));
  const float one = 1.0F, zero = 0.0F;
  for (std::size_t node = 0; node < nodes; ++node) {
    if (stop != nullptr && stop->load()) return false;
    const Supernode sn = supernode(symbolic, node);
    const int width = sn.end - sn.first;
    float* block = x_.get() + sn.place;
    for (int r = 0; r < sn.rowCount; ++r) rowPlace[s[sn.rowStart + r]] = r;
    std::fill(block, block + static_cast<std::size_t>(sn.rowCount) * width, 0.0F);
    for (int j = sn.first; j < sn.end; ++j) {
      float* column = block + static_cast<std::size_t>(j - sn.first) * sn.rowCount;
      for (int k = columns[j]; k < columns[j + 1]; ++k) {
        column[rowPlace[rows[k]]] = static_cast<float>(values[source[k]]);
      }
    }
    for (int d = head[node]; d != -1;) {
      const int after = next[d];
      const Supernode dn = supernode(symbolic, static_cast<std::size_t>(d));
      const int dWidth = dn.end - dn.first;
      const int top = dn.rowStart + reached[d];  // its first row in this supernode
      int inside = top;
      while (inside < dn.rowStart + dn.rowCount && s[inside] < sn.end) ++inside;
      const int rows1 = inside - top;                     // its rows among these columns
      const int rows2 = dn.rowStart + dn.rowCount - top;  // and all its rows from there
      const float* l = x_.get() + dn.place + reached[d];  // leading dimension dn.rowCount
      // C = L_d(top.., :) L_d(top..inside, :)^T: rows2 x rows1, leading dimension rows2.
      ssyrk_("L", "N", &rows1, &dWidth, &one, l, &dn.rowCount, &zero, update.data(), &rows2, 1, 1);
      const int rows3 = rows2 - rows1;
      if (rows3 > 0) {
        sgemm_("N", "T", &rows3, &rows1, &dWidth, &one, l + rows1, &dn.rowCount, l, &dn.rowCount,
               &zero, update.data() + rows1, &rows2, 1, 1);
      }
      for (int j = 0; j < rows1; ++j) {
        float* column = block + static_cast<std::size_t>(s[top + j] - sn.first) * sn.rowCount;
        const float* c = update.data() + static_cast<std::size_t>(j) * rows2;
        for (int i = j; i < rows2; ++i) column[rowPlace[s[top + i]]] -= c[i];
      }
      reached[d] += rows1;
      if (reached[d] < dn.rowCount) {
        const int target = superOf_[s[dn.rowStart + reached[d]]];
        next[d] = head[target];
        head[target] = d;
      }
      d = after;
    }
    int info = 0;
    spotrf_("L", &width, block, &sn.rowCount, &info, 1);
    if (info != 0) return false;
    const int below = sn.rowCount - width;
    if (below > 0) {
      strsm_("R", "L", "T", "N", &below, &width, &one, block, &sn.rowCount, block + width,
             &sn.rowCount, 1, 1, 1, 1);
      reached[node] = width;
      const int target = superOf_[s[sn.rowStart + width]];
      next[node] = head[target];
      head[target] = static_cast<int>(node);
    }
  }
  return true;
}

void SingleSupernodalFactor::solveLower(float* b) const {
  const auto* s = static_cast<const int*>(symbolic_->s);
  const int inc = 1;
  const float zero = 0.0F, minusOne = -1.0F;
  for (std::size_t node = 0; node < symbolic_->nsuper; ++node) {
    const Supernode sn = supernode(*symbolic_, node);
    const int width = sn.end - sn.first, below = sn.rowCount - width;
    const float* block = x_.get() + sn.place;
    strsv_("L", "N", "N", &width, block, &sn.rowCount, b + sn.first, &inc, 1, 1, 1);
    if (below == 0) continue;
    work_.resize(static_cast<std::size_t>(below));
    sgemv_("N", &below, &width, &minusOne, block + width, &sn.rowCount, b + sn.first, &inc, &zero,
           work_.data(), &inc, 1);
    for (int r = 0; r < below; ++r) b[s[sn.rowStart + width + r]] += work_[r];
  }
}

void SingleSupernodalFactor::solveUpper(float* b) const {
  const auto* s = static_cast<const int*>(symbolic_->s);
  const int inc = 1;
  const float one = 1.0F, minusOne = -1.0F;
  for (std::size_t node = symbolic_->nsuper; node-- > 0;) {
    const Supernode sn = supernode(*symbolic_, node);
    const int width = sn.end - sn.first, below = sn.rowCount - width;
    const float* block = x_.get() + sn.place;
    if (below > 0) {
      work_.resize(static_cast<std::size_t>(below));
      for (int r = 0; r < below; ++r) work_[r] = b[s[sn.rowStart + width + r]];
      sgemv_("T", &below, &width, &minusOne, block + width, &sn.rowCount, work_.data(), &inc, &one,
             b + sn.first, &inc, 1);
    }
    strsv_("L", "T", "N", &width, block, &sn.rowCount, b + sn.first, &inc, 1, 1, 1);
  }
}

void SingleSupernodalFactor::release() {
  x_.reset();
  size_ = 0;
  symbolic_ = nullptr;
}

const float* SingleSupernodalFactor::block(std::size_t node) const {
  return x_.get() + supernode(*symbolic_, node).place;
}

}  // namespace granpile
