#include "granpile/linalg/supernodal_halves.hpp"

#include <cholmod.h>
#include <dlfcn.h>

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <numeric>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "granpile/core/parallel.hpp"
#include "granpile/linalg/blas_setup.hpp"
#include "granpile/linalg/cholmod_view.hpp"
#include "granpile/linalg/fill_ordering.hpp"
#include "granpile/linalg/single_supernodal.hpp"

// BLAS and LAPACK (Fortran interface: each character argument has a hidden length).
extern "C" {
void dsyrk_(  // NOLINT(readability-identifier-naming): the library's name
    const char* uplo, const char* trans, const int* n, const int* k, const double* alpha,
    const double* a, const int* lda, const double* beta, double* c, const int* ldc, std::size_t,
    std::size_t);
void dpotrf_(  // NOLINT(readability-identifier-naming)
    const char* uplo, const int* n, double* a, const int* lda, int* info, std::size_t);
}

namespace granpile {
namespace {

// Set on a thread while its half's factorisation may be stopped: when it points to true.
thread_local const std::atomic<bool>* stopFactorisation = nullptr;

}  // namespace
}  // namespace granpile

// A half that is not positive definite makes the whole matrix indefinite, and its twin's
// factorisation, which may take as long again, is wasted. CHOLMOD has no option or callback that
// stops a factorisation under way (its Common holds only an error handler, called after the fact),
// but its supernodal loop returns at the first diagonal block whose dpotrf reports a pivot that is
// not positive (with quick_return_if_not_posdef). This definition, which the dynamic linker binds
// CHOLMOD's calls to, reports one for a half whose twin has already failed; every other call goes
// to LAPACK's own dpotrf. (CHOLMOD passes no hidden length for `uplo`; LAPACK reads only its first
// character.) tests/unit/linalg/sparse_cholesky_test.cpp checks that CHOLMOD's calls reach it, and
// that a factorisation after a stopped one gives the bits it gives alone.
extern "C" void dpotrf_(  // NOLINT(readability-identifier-naming)
    const char* uplo, const int* n, double* a, const int* lda, int* info, std::size_t length) {
  using Dpotrf = void(const char*, const int*, double*, const int*, int*, std::size_t);
  static Dpotrf* const lapack = reinterpret_cast<Dpotrf*>(dlsym(RTLD_NEXT, "dpotrf_"));
  if (lapack == nullptr) {  // granpile links LAPACK: only a broken installation gets here
    std::fputs("granpile: LAPACK's dpotrf_ is not loaded\n", stderr);
    std::abort();
  }
  if (granpile::stopFactorisation != nullptr && granpile::stopFactorisation->load()) {
    *info = 1;
    return;
  }
  lapack(uplo, n, a, lda, info, length);
}

namespace granpile {
namespace {

using SparseMatrix = Eigen::SparseMatrix<double>;

void check(const cholmod_common& c) {
  if (c.status == CHOLMOD_OUT_OF_MEMORY) throw std::bad_alloc();
  if (c.status < CHOLMOD_OK) {
    throw std::runtime_error("CHOLMOD failed with status " + std::to_string(c.status));
  }
}

}  // namespace

// One principal submatrix: its interior unknowns in AMD's order, then the separator's.
struct SupernodalHalves::Half {
  Half() {
    cholmod_start(&c);
    c.nmethods = 1;
    c.method[0].ordering = CHOLMOD_NATURAL;  // the order given is already AMD's
    c.postorder = 0;                         // which would mix interior and separator
    c.supernodal = CHOLMOD_SUPERNODAL;
    // Supernodes amalgamated up to 8, 32 and 128 columns with at most 80, 20 and 5 % added
    // zeros, twice CHOLMOD's own (4, 16, 48; 80, 10, 5 %): larger dense blocks keep the BLAS
    // kernels busier for a few percent more memory, and still larger ones hold more without
    // running faster.
    c.nrelax[0] = 8;
    c.nrelax[1] = 32;
    c.nrelax[2] = 128;
    c.zrelax[0] = 0.8;
    c.zrelax[1] = 0.2;
    c.zrelax[2] = 0.05;
    c.quick_return_if_not_posdef = 1;
    c.print = 0;  // a matrix that is not positive definite is an answer here, not an error
  }
  ~Half() {
    cholmod_free_factor(&factor, &c);
    cholmod_finish(&c);
  }
  Half(const Half&) = delete;
  Half& operator=(const Half&) = delete;

  int size() const { return static_cast<int>(global.size()); }

  // The submatrix's lower triangle in the order of `interiorUnknowns`, then `separator`, and its
  // factor's structure.
  void analyse(const SparseMatrix& lower, const std::vector<int>& interiorUnknowns,
               const std::vector<int>& separator) {
    cholmod_free_factor(&factor, &c);  // before this analysis's work arrays are allocated
    const int n = static_cast<int>(lower.rows());
    interior = static_cast<int>(interiorUnknowns.size());
    global = interiorUnknowns;
    global.insert(global.end(), separator.begin(), separator.end());
    std::vector<int> local(static_cast<std::size_t>(n), -1);
    for (int k = 0; k < size(); ++k) local[global[k]] = k;
    // The lower triangle in the local order, by a counting sort on columns; `source` maps each
    // entry to its place in `lower`'s values.
    std::vector<std::pair<int, int>> entries;  // (local column, local row)
    std::vector<int> from;
    for (int j = 0; j < n; ++j) {
      if (local[j] < 0) continue;
      for (SparseMatrix::InnerIterator it(lower, j); it; ++it) {
        const int i = local[it.row()];
        if (i < 0) continue;
        entries.emplace_back(std::min(i, local[j]), std::max(i, local[j]));
        from.push_back(static_cast<int>(&it.value() - lower.valuePtr()));
      }
    }
    columns.assign(static_cast<std::size_t>(size()) + 1, 0);
    for (const auto& e : entries) ++columns[static_cast<std::size_t>(e.first) + 1];
    std::partial_sum(columns.begin(), columns.end(), columns.begin());
    std::vector<int> next(columns.begin(), columns.end() - 1);
    std::vector<std::size_t> byPlace(entries.size());
    for (std::size_t k = 0; k < entries.size(); ++k) byPlace[next[entries[k].first]++] = k;
    for (int j = 0; j < size(); ++j) {  // CHOLMOD wants each column's rows sorted
      std::sort(
          byPlace.begin() + columns[j], byPlace.begin() + columns[j + 1],
          [&](std::size_t a, std::size_t b) { return entries[a].second < entries[b].second; });
    }
    rows.resize(entries.size());
    source.resize(entries.size());
    for (std::size_t k = 0; k < byPlace.size(); ++k) {
      rows[k] = entries[byPlace[k]].second;
      source[k] = from[byPlace[k]];
    }
    cholmod_sparse a = lowerView(size(), columns.data(), rows.data(), nullptr);
    factor = cholmod_analyze(&a, &c);
    check(c);
    cholmod_free_work(&c);  // the analysis's work arrays, which a factorisation sizes anew
  }

  // True when positive definite; then `trailing` holds the separator's block of the factor.
  // Only one factor is held: CHOLMOD's values are freed for a single-precision one, and the
  // single-precision one for CHOLMOD's.
  bool factorise(const SparseMatrix& lower, bool inSingle) {
    single = inSingle;
    if (single) {
      if (factor->xtype != CHOLMOD_PATTERN) {
        cholmod_change_factor(CHOLMOD_PATTERN, 1, 1, 1, 1, factor, &c);
        check(c);
      }
      if (!singleFactor.factorise(*factor, columns.data(), rows.data(), lower.valuePtr(),
                                  source.data(), stopFactorisation)) {
        return false;
      }
    } else {
      singleFactor.release();
      // CHOLMOD's copy of the submatrix's values, for this factorisation only.
      std::vector<double> values(rows.size());
      for (std::size_t k = 0; k < values.size(); ++k) values[k] = lower.valuePtr()[source[k]];
      cholmod_sparse a = lowerView(size(), columns.data(), rows.data(), values.data());
      cholmod_factorize(&a, factor, &c);
      cholmod_free_work(&c);
      if (c.status == CHOLMOD_NOT_POSDEF) return false;
      check(c);
    }
    readTrailingBlock();
    // T T^T, lower triangle, by BLAS (Eigen's own product runs without AVX in this build).
    const int ns = size() - interior;
    product.setZero(ns, ns);
    const double one = 1.0;
    if (ns > 0) {
      dsyrk_("L", "N", &ns, &ns, &one, trailing.data(), &ns, &one, product.data(), &ns, 1, 1);
    }
    return true;
  }

  // The factor's columns from `interior` on, rows and columns counted from there: in a
  // supernode of columns k1..k2-1 with the row list s[pi..pi+nrow), L(s[pi+r], k1+c) is
  // x[px + c nrow + r], c = column - k1 (CHOLMOD's supernodal layout).
  void readTrailingBlock() {
    const int ns = size() - interior;
    trailing.setZero(ns, ns);
    const auto* super = static_cast<const int*>(factor->super);
    const auto* pi = static_cast<const int*>(factor->pi);
    const auto* px = static_cast<const int*>(factor->px);
    const auto* s = static_cast<const int*>(factor->s);
    const auto* x = static_cast<const double*>(factor->x);
    for (std::size_t node = 0; node < factor->nsuper; ++node) {
      const int first = super[node], end = super[node + 1];
      if (end <= interior) continue;
      const int rowCount = pi[node + 1] - pi[node];
      const float* block = single ? singleFactor.block(node) : nullptr;
      for (int column = std::max(first, interior); column < end; ++column) {
        const int offset = column - first;
        for (int r = offset; r < rowCount; ++r) {
          const std::size_t place = static_cast<std::size_t>(offset) * rowCount + r;
          trailing(s[pi[node] + r] - interior, column - interior) =
              single ? block[place] : x[px[node] + place];
        }
      }
    }
  }

  Eigen::VectorXd solve(int system, Eigen::VectorXd b) {
    if (single) {
      Eigen::VectorXf y = b.cast<float>();
      if (system == CHOLMOD_L) {
        singleFactor.solveLower(y.data());
      } else {
        singleFactor.solveUpper(y.data());
      }
      b = y.cast<double>();
      return b;
    }
    cholmod_dense view = Eigen::viewAsCholmod(b);
    cholmod_dense* x = cholmod_solve(system, factor, &view, &c);
    check(c);
    Eigen::VectorXd result =
        Eigen::Map<const Eigen::VectorXd>(static_cast<const double*>(x->x), b.size());
    cholmod_free_dense(&x, &c);
    return result;
  }

  cholmod_common c{};
  cholmod_factor* factor = nullptr;
  bool single = false;  // the factor is singleFactor, not CHOLMOD's
  SingleSupernodalFactor singleFactor;
  std::vector<int> global;  // local index -> the matrix's
  int interior = 0;
  std::vector<int> columns, rows;
  std::vector<int> source;   // entries of `lower`, indexed by Eigen's int, as its own are
  Eigen::MatrixXd trailing;  // lower triangular
  Eigen::MatrixXd product;   // trailing trailing^T, lower triangle
};

SupernodalHalves::SupernodalHalves(FillOrdering ordering) : ordering_(ordering) {}
SupernodalHalves::~SupernodalHalves() = default;

void SupernodalHalves::analyse(const SparseMatrix& lower, std::span<const std::int8_t> sides) {
  const int n = static_cast<int>(lower.rows());
  std::vector<int> part(static_cast<std::size_t>(n), 0);  // 0, 1, or 2: the separator
  if (n >= kSplitUnknowns && sides.size() == static_cast<std::size_t>(n)) {
    part.assign(sides.begin(), sides.end());
    for (int j = 0; j < n; ++j) {
      for (SparseMatrix::InnerIterator it(lower, j); it; ++it) {
        if (sides[it.row()] != sides[j]) part[sides[j] == 0 ? j : it.row()] = 2;
      }
    }
  }
  halves_.clear();
  halves_.push_back(std::make_unique<Half>());
  // Each half's interior in the order the ordering gives the whole matrix: eliminated in that
  // order, with the separator last, the interior fills no more than in the whole factor; the
  // separator's dense block, in both halves, adds the rest (much less than AMD on each half alone
  // would add).
  const std::vector<int> order =
      fillOrdering(ordering_, n, lower.outerIndexPtr(), lower.innerIndexPtr());
  std::vector<std::vector<int>> interior(2);
  separator_.clear();
  for (const int i : order) {
    if (part[i] != 2) interior[part[i]].push_back(i);
  }
  for (int i = 0; i < n; ++i) {
    if (part[i] == 2) separator_.push_back(i);
  }
  if (!interior[1].empty()) halves_.push_back(std::make_unique<Half>());
  parallelTasks(static_cast<int>(halves_.size()),
                [&](int h) { halves_[h]->analyse(lower, interior[h], separator_); });
  // H_SS, from the first half's submatrix, whose last columns are the separator's.
  separatorEntries_.clear();
  separatorPlaces_.clear();
  const Half& first = *halves_[0];
  for (int column = first.interior; column < first.size(); ++column) {
    for (int k = first.columns[column]; k < first.columns[column + 1]; ++k) {
      separatorEntries_.push_back(first.source[k]);
      separatorPlaces_.emplace_back(first.rows[k] - first.interior, column - first.interior);
    }
  }
}

// Every CHOLMOD call runs inside parallelTasks, whose tasks keep OpenMP inactive: CHOLMOD 3 runs
// loops of its supernodal factorisation on 4 OpenMP threads, a number compiled into the library
// (CHOLMOD_OMP_NUM_THREADS), which on two cores wait for each other and take up to twice as long.
//
// H is positive definite only if both halves are, so a half that fails stops the other one
// (dpotrf_ above), or, one after the other, the other one does not start: the factorisations
// that succeed are the same whichever half failed first.
bool SupernodalHalves::factorise(const SparseMatrix& lower, bool single) {
  single_ = single;
  std::vector<char> definite(halves_.size(), 0);
  std::atomic<bool> failed = false;
  parallelTasks(
      static_cast<int>(halves_.size()),
      [&](int h) {
        if (failed) return;
        stopFactorisation = &failed;
        definite[h] = halves_[h]->factorise(lower, single_) ? 1 : 0;
        stopFactorisation = nullptr;
        if (!definite[h]) failed = true;
      },
      setUpBlas().concurrentCalls);
  if (std::find(definite.begin(), definite.end(), 0) != definite.end()) return false;
  if (separator_.empty()) return true;
  const Eigen::Index ns = separatorSize();
  schur_.setZero(ns, ns);
  for (std::size_t k = 0; k < separatorEntries_.size(); ++k) {
    schur_(separatorPlaces_[k].first, separatorPlaces_[k].second) =
        -lower.valuePtr()[separatorEntries_[k]];
  }
  for (const auto& half : halves_) {
    schur_ += half->product;
    half->product = Eigen::MatrixXd();  // not held until the next factorisation
  }
  const int n = static_cast<int>(ns);
  int info = 0;
  dpotrf_("L", &n, schur_.data(), &n, &info, 1);
  return info == 0;
}

// With each half's factor [L_II 0; L_SI T]: its forward solve on [b_I; 0] ends in y_S with
// L_SI L_II^-1 b_I = -T y_S, so the separator solves S x_S = b_S + sum T y_S; the backward solve
// on [y_I; T^T x_S] then gives the half's x_I (and x_S again).
Eigen::VectorXd SupernodalHalves::solve(const Eigen::VectorXd& b) const {
  const Eigen::Index ns = separatorSize();
  std::vector<Eigen::VectorXd> forward(halves_.size());
  parallelTasks(
      static_cast<int>(halves_.size()),
      [&](int h) {
        Half& half = *halves_[h];
        Eigen::VectorXd local = Eigen::VectorXd::Zero(half.size());
        for (int k = 0; k < half.interior; ++k) local[k] = b[half.global[k]];
        forward[h] = half.solve(CHOLMOD_L, std::move(local));
      },
      setUpBlas().concurrentCalls);
  Eigen::VectorXd xS(ns);
  if (ns > 0) {
    Eigen::VectorXd rS(ns);
    for (Eigen::Index k = 0; k < ns; ++k) rS[k] = b[separator_[k]];
    for (std::size_t h = 0; h < halves_.size(); ++h) {
      rS += halves_[h]->trailing.triangularView<Eigen::Lower>() * forward[h].tail(ns);
    }
    const auto factor = schur_.triangularView<Eigen::Lower>();
    factor.solveInPlace(rS);
    factor.transpose().solveInPlace(rS);
    xS = rS;
  }
  Eigen::VectorXd x(b.size());
  parallelTasks(
      static_cast<int>(halves_.size()),
      [&](int h) {
        Half& half = *halves_[h];
        Eigen::VectorXd& y = forward[h];
        if (ns > 0) y.tail(ns) = half.trailing.triangularView<Eigen::Lower>().transpose() * xS;
        const Eigen::VectorXd local = half.solve(CHOLMOD_Lt, std::move(y));
        for (int k = 0; k < half.interior; ++k) x[half.global[k]] = local[k];
      },
      setUpBlas().concurrentCalls);
  for (Eigen::Index k = 0; k < ns; ++k) x[separator_[k]] = xS[k];
  return x;
}

}  // namespace granpile
