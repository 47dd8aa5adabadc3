#pragma once
/// lowerView: CHOLMOD's description, without a copy, of the lower triangle of an n x n symmetric
/// matrix in compressed columns (`columns`: n + 1 starts, `rows` sorted in each column), with its
/// `values`, or of its pattern alone where `values` is null.

#include <cholmod.h>

#include <cstddef>

namespace granpile {

inline cholmod_sparse lowerView(int n, int* columns, int* rows, double* values) {
  cholmod_sparse a{};
  a.nrow = a.ncol = static_cast<std::size_t>(n);
  a.nzmax = static_cast<std::size_t>(columns[n]);
  a.p = columns;
  a.i = rows;
  a.x = values;
  a.stype = -1;  // the lower triangle
  a.itype = CHOLMOD_INT;
  a.xtype = values != nullptr ? CHOLMOD_REAL : CHOLMOD_PATTERN;
  a.dtype = CHOLMOD_DOUBLE;
  a.sorted = 1;
  a.packed = 1;
  return a;
}

}  // namespace granpile
