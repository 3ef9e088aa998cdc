#include "framework/small_matvec.hpp"

#include <cstddef>

namespace piezosim::small_matvec {
namespace {

/// Compile-time rows, run-time columns: each column's update is N multiply-adds, two rows to an
/// SSE2 register when N is even (GCC vector extension, may_alias over the doubles; the same
/// products and sums, so the same bits as one row at a time). W3's plant: 8 rows; 9 columns
/// for its derivative [A B], 11 for its exact step with the sine's state.
template <int N>
void multiply_rows(int cols, const double* __restrict columns, const double* __restrict v,
                   double* __restrict y) {
  if constexpr (N % 2 == 0) {
    using Pair = double __attribute__((vector_size(16), aligned(8), may_alias));
    Pair sum[N / 2] = {};
    for (int j = 0; j < cols; ++j) {
      const Pair u = {v[j], v[j]};
      const double* column = columns + static_cast<std::ptrdiff_t>(j) * N;
      for (int p = 0; p < N / 2; ++p)
        sum[p] += *reinterpret_cast<const Pair*>(column + 2 * static_cast<std::ptrdiff_t>(p)) * u;
    }
    for (int p = 0; p < N / 2; ++p)
      *reinterpret_cast<Pair*>(y + 2 * static_cast<std::ptrdiff_t>(p)) = sum[p];
  } else {
    double sum[N] = {};
    for (int j = 0; j < cols; ++j) {
      const double u = v[j];
      const double* column = columns + static_cast<std::ptrdiff_t>(j) * N;
      for (int i = 0; i < N; ++i) sum[i] += column[i] * u;
    }
    for (int i = 0; i < N; ++i) y[i] = sum[i];
  }
}

}  // namespace

void multiply(int n, int cols, const double* __restrict columns, const double* __restrict v,
              double* __restrict y) {
  // The same sums in the same order on every path: Σⱼ column_j·v_j from zero, j ascending.
  switch (n < 16 && cols < 16 ? n * 16 + cols : -1) {
    case 1 * 16 + 2:
      return multiply_fixed<1, 2>(columns, v, y);
    case 2 * 16 + 3:
      return multiply_fixed<2, 3>(columns, v, y);
    case 2 * 16 + 4:
      return multiply_fixed<2, 4>(columns, v, y);
    case 3 * 16 + 4:
      return multiply_fixed<3, 4>(columns, v, y);
    case 4 * 16 + 5:
      return multiply_fixed<4, 5>(columns, v, y);
    default:
      break;
  }
  switch (n) {
    case 1:
      return multiply_rows<1>(cols, columns, v, y);
    case 2:
      return multiply_rows<2>(cols, columns, v, y);
    case 3:
      return multiply_rows<3>(cols, columns, v, y);
    case 4:
      return multiply_rows<4>(cols, columns, v, y);
    case 5:
      return multiply_rows<5>(cols, columns, v, y);
    case 6:
      return multiply_rows<6>(cols, columns, v, y);
    case 7:
      return multiply_rows<7>(cols, columns, v, y);
    case 8:
      return multiply_rows<8>(cols, columns, v, y);
    case 9:
      return multiply_rows<9>(cols, columns, v, y);
    case 10:
      return multiply_rows<10>(cols, columns, v, y);
    case 11:
      return multiply_rows<11>(cols, columns, v, y);
    case 12:
      return multiply_rows<12>(cols, columns, v, y);
    default:
      break;
  }
  for (int i = 0; i < n; ++i) y[i] = 0.0;
  for (int j = 0; j < cols; ++j) {
    const double* column = columns + static_cast<std::ptrdiff_t>(j) * n;
    const double u = v[j];
    for (int i = 0; i < n; ++i) y[i] += column[i] * u;
  }
}

}  // namespace piezosim::small_matvec
