// Small dense matrix–vector products, y = M v, for the sizes of plants (1–20 rows).
//
// M is stored column by column, so y = Σⱼ column_j·v_j runs down contiguous columns and two
// rows share an SSE2 register. At these sizes Eigen's dynamic-size product costs more in
// dispatch than in arithmetic (W3's 8 × 9 derivative: ~520 instructions through Eigen, ~216
// here).
// Every path forms the same sums in the same order, Σⱼ column_j·v_j from zero with j
// ascending, so the result does not depend on which path a size takes.
#pragma once

namespace piezosim::small_matvec {

/// y = M v for an n × cols column-major M; y must not overlap M or v.
void multiply(int n, int cols, const double* __restrict columns, const double* __restrict v,
              double* __restrict y);

/// Compile-time sizes: fully unrolled.
template <int N, int Cols>
inline void multiply_fixed(const double* columns, const double* v, double* y) {
  double sum[N] = {};
  for (int j = 0; j < Cols; ++j) {
    for (int i = 0; i < N; ++i) sum[i] += columns[j * N + i] * v[j];
  }
  for (int i = 0; i < N; ++i) y[i] = sum[i];
}

}  // namespace piezosim::small_matvec
