#include "solvers/serial_vector_kernels.hpp"

#include <cmath>
#include <cstddef>

namespace piezosim::sundials {
namespace {

// Two doubles in one SSE2 register (GCC vector extension; may_alias and aligned(8): it is laid
// over the vectors' double arrays, which are 8-byte aligned).
using Pair = double __attribute__((vector_size(16), aligned(8), may_alias));

inline double* data(N_Vector v) { return NV_DATA_S(v); }
inline std::ptrdiff_t length(N_Vector v) { return NV_LENGTH_S(v); }
inline Pair load(const double* p) { return *reinterpret_cast<const Pair*>(p); }
inline void store(double* p, Pair value) { *reinterpret_cast<Pair*>(p) = value; }
inline Pair splat(double value) { return Pair{value, value}; }

// z = Σᵢ cᵢ Xᵢ, i ascending, for vectors of 2·P entries: the P sums stay in registers while the
// vectors stream past, one multiply-add per pair of entries.
template <int P>
void combine_pairs(int nvec, const sunrealtype* c, const double* const* x, double* z) {
  Pair sum[P];
  for (int p = 0; p < P; ++p) sum[p] = splat(c[0]) * load(x[0] + std::ptrdiff_t{2} * p);
  for (int i = 1; i < nvec; ++i) {
    const Pair ci = splat(c[i]);
    const double* xi = x[i];
    for (int p = 0; p < P; ++p) sum[p] += ci * load(xi + std::ptrdiff_t{2} * p);
  }
  for (int p = 0; p < P; ++p) store(z + std::ptrdiff_t{2} * p, sum[p]);
}

// Any length: entry pairs in the outer loop.
void combine_any(int nvec, const sunrealtype* c, const double* const* x, double* z,
                 std::ptrdiff_t n) {
  std::ptrdiff_t j = 0;
  for (; j + 2 <= n; j += 2) {
    Pair sum = splat(c[0]) * load(x[0] + j);
    for (int i = 1; i < nvec; ++i) sum += splat(c[i]) * load(x[i] + j);
    store(z + j, sum);
  }
  if (j < n) {
    double sum = c[0] * x[0][j];
    for (int i = 1; i < nvec; ++i) sum += c[i] * x[i][j];
    z[j] = sum;
  }
}

// z = Σᵢ cᵢ Xᵢ. Every entry of z is written after all its inputs are read, so z may be any of
// the Xᵢ (SUNDIALS allows X[0]).
int linear_combination(int nvec, sunrealtype* c, N_Vector* X, N_Vector z) {
  if (nvec < 1) return -1;
  constexpr int kMaxInline = 16;  // ERKStep's largest tables have 13 stages
  if (nvec > kMaxInline) return N_VLinearCombination_Serial(nvec, c, X, z);
  const double* x[kMaxInline];
  for (int i = 0; i < nvec; ++i) x[i] = data(X[i]);
  double* zd = data(z);
  switch (length(z)) {
    case 2:
      return combine_pairs<1>(nvec, c, x, zd), 0;
    case 4:
      return combine_pairs<2>(nvec, c, x, zd), 0;
    case 6:
      return combine_pairs<3>(nvec, c, x, zd), 0;
    case 8:
      return combine_pairs<4>(nvec, c, x, zd), 0;
    case 10:
      return combine_pairs<5>(nvec, c, x, zd), 0;
    case 12:
      return combine_pairs<6>(nvec, c, x, zd), 0;
    default:
      return combine_any(nvec, c, x, zd, length(z)), 0;
  }
}

// Z[i] = a[i] x + Y[i]; Z[i] may be Y[i].
int scale_add_multi(int nvec, sunrealtype* a, N_Vector x, N_Vector* Y, N_Vector* Z) {
  if (nvec < 1) return -1;
  const double* xd = data(x);
  const std::ptrdiff_t n = length(x);
  for (int i = 0; i < nvec; ++i) {
    const double* yd = data(Y[i]);
    double* zd = data(Z[i]);
    for (std::ptrdiff_t j = 0; j < n; ++j) zd[j] = a[i] * xd[j] + yd[j];
  }
  return 0;
}

// z_j = f(x_j) for every entry; z may be x.
template <class F>
inline void map_entries(N_Vector x, N_Vector z, F f) {
  const double* xd = data(x);
  double* zd = data(z);
  const std::ptrdiff_t n = length(z);
  for (std::ptrdiff_t j = 0; j < n; ++j) zd[j] = f(xd[j]);
}

void linear_sum(sunrealtype a, N_Vector x, sunrealtype b, N_Vector y, N_Vector z) {
  const double* xd = data(x);
  const double* yd = data(y);
  double* zd = data(z);
  const std::ptrdiff_t n = length(z);
  for (std::ptrdiff_t j = 0; j < n; ++j) zd[j] = a * xd[j] + b * yd[j];
}

void scale(sunrealtype c, N_Vector x, N_Vector z) {
  if (c == 1.0) {
    if (data(x) != data(z)) map_entries(x, z, [](double v) { return v; });
    return;
  }
  map_entries(x, z, [c](double v) { return c * v; });
}

void constant(sunrealtype c, N_Vector z) {
  double* zd = data(z);
  const std::ptrdiff_t n = length(z);
  for (std::ptrdiff_t j = 0; j < n; ++j) zd[j] = c;
}

void absolute(N_Vector x, N_Vector z) {
  map_entries(x, z, [](double v) { return std::fabs(v); });
}

void inverse(N_Vector x, N_Vector z) {
  map_entries(x, z, [](double v) { return 1.0 / v; });
}

void add_constant(N_Vector x, sunrealtype b, N_Vector z) {
  map_entries(x, z, [b](double v) { return v + b; });
}

void product(N_Vector x, N_Vector y, N_Vector z) {
  const double* xd = data(x);
  const double* yd = data(y);
  double* zd = data(z);
  const std::ptrdiff_t n = length(z);
  for (std::ptrdiff_t j = 0; j < n; ++j) zd[j] = xd[j] * yd[j];
}

// Σ (xⱼ wⱼ)², even and odd entries in two running sums.
sunrealtype weighted_square_sum(N_Vector x, N_Vector w) {
  const double* xd = data(x);
  const double* wd = data(w);
  const std::ptrdiff_t n = length(x);
  Pair sums = splat(0.0);
  std::ptrdiff_t j = 0;
  for (; j + 2 <= n; j += 2) {
    const Pair p = load(xd + j) * load(wd + j);
    sums += p * p;
  }
  double sum = sums[0] + sums[1];
  if (j < n) sum += (xd[j] * wd[j]) * (xd[j] * wd[j]);
  return sum;
}

sunrealtype wrms_norm(N_Vector x, N_Vector w) {
  const std::ptrdiff_t n = length(x);
  if (n == 0) return 0.0;
  return std::sqrt(weighted_square_sum(x, w) / static_cast<double>(n));
}

sunrealtype max_norm(N_Vector x) {
  const double* xd = data(x);
  const std::ptrdiff_t n = length(x);
  double largest = 0.0;
  for (std::ptrdiff_t j = 0; j < n; ++j) {
    const double a = std::fabs(xd[j]);
    if (a > largest) largest = a;  // as the serial module compares (a NaN entry is skipped)
  }
  return largest;
}

}  // namespace

void install_serial_vector_kernels(N_Vector v) {
  N_Vector_Ops ops = v->ops;
  ops->nvlinearcombination = linear_combination;
  ops->nvscaleaddmulti = scale_add_multi;
  ops->nvlinearsum = linear_sum;
  ops->nvscale = scale;
  ops->nvconst = constant;
  ops->nvabs = absolute;
  ops->nvinv = inverse;
  ops->nvaddconst = add_constant;
  ops->nvprod = product;
  ops->nvwsqrsumlocal = weighted_square_sum;
  ops->nvwrmsnorm = wrms_norm;
  ops->nvmaxnorm = max_norm;
  ops->nvmaxnormlocal = max_norm;
}

}  // namespace piezosim::sundials
