// The vector kernels installed on the integrators' serial vectors, against the serial module's
// own operations (N_V*_Serial) on the same data: every length path (pairs, odd tails, the
// unrolled sizes, beyond them), every aliasing SUNDIALS allows, and the fallback for long sums.
#include "solvers/serial_vector_kernels.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <random>
#include <vector>

#include "solvers/sundials_common.hpp"

using namespace piezosim::sundials;

namespace {

struct Vectors {
  Vectors(int length, int count, SUNContext ctx, std::mt19937& rng) {
    std::uniform_real_distribution<double> value(-2.0, 2.0);
    for (int i = 0; i < count; ++i) {
      mine.push_back(make_vector(length, ctx));             // the kernels installed
      plain.push_back(Vector(N_VNew_Serial(length, ctx)));  // the serial module's operations
      for (int j = 0; j < length; ++j) {
        const double v = value(rng);
        NV_Ith_S(mine.back().get(), j) = v;
        NV_Ith_S(plain.back().get(), j) = v;
      }
    }
  }
  N_Vector m(int i) const { return mine[static_cast<std::size_t>(i)].get(); }
  N_Vector p(int i) const { return plain[static_cast<std::size_t>(i)].get(); }
  std::vector<Vector> mine, plain;
};

// Equal entry by entry, to a few ulps of the terms' size (the norm sums in another order).
void check_same(N_Vector a, N_Vector b, double scale = 1.0) {
  REQUIRE(NV_LENGTH_S(a) == NV_LENGTH_S(b));
  for (sunindextype j = 0; j < NV_LENGTH_S(a); ++j) {
    CHECK(std::abs(NV_Ith_S(a, j) - NV_Ith_S(b, j)) <= 1e-15 * scale);
  }
}

}  // namespace

TEST_CASE("serial vector kernels: installed on make_vector's vectors and their clones") {
  Context ctx;
  Vector v = make_vector(5, ctx);
  // Compared as booleans: doctest cannot print function pointers.
  const bool replaced = v->ops->nvlinearcombination != N_VLinearCombination_Serial &&
                        v->ops->nvwrmsnorm != N_VWrmsNorm_Serial;
  CHECK(replaced);
  N_Vector clone = N_VClone(v.get());
  const bool inherited = clone->ops->nvlinearcombination == v->ops->nvlinearcombination &&
                         clone->ops->nvwrmsnorm == v->ops->nvwrmsnorm;
  CHECK(inherited);
  N_VDestroy(clone);
}

TEST_CASE("serial vector kernels: linear combination as the serial module, any aliasing") {
  Context ctx;
  std::mt19937 rng(7);
  for (int length : {1, 2, 3, 4, 7, 8, 9, 12, 13, 31}) {
    for (int nvec : {1, 2, 3, 7, 16, 20}) {
      CAPTURE(length);
      CAPTURE(nvec);
      Vectors v(length, nvec + 1, ctx, rng);
      std::vector<double> c(static_cast<std::size_t>(nvec));
      std::uniform_real_distribution<double> coefficient(-1.5, 1.5);
      for (double& ci : c) ci = coefficient(rng);
      std::vector<N_Vector> xm, xp;
      for (int i = 0; i < nvec; ++i) {
        xm.push_back(v.m(i));
        xp.push_back(v.p(i));
      }
      // z distinct from the inputs.
      CHECK(N_VLinearCombination(nvec, c.data(), xm.data(), v.m(nvec)) == 0);
      CHECK(N_VLinearCombination_Serial(nvec, c.data(), xp.data(), v.p(nvec)) == 0);
      check_same(v.m(nvec), v.p(nvec), 2.0 * nvec);
      // z = X[0] (what ERKStep does for its stages): the inputs are read before z is written.
      CHECK(N_VLinearCombination(nvec, c.data(), xm.data(), v.m(0)) == 0);
      CHECK(N_VLinearCombination_Serial(nvec, c.data(), xp.data(), v.p(0)) == 0);
      check_same(v.m(0), v.p(0), 2.0 * nvec);
    }
  }
}

TEST_CASE("serial vector kernels: the element-wise operations and the norms") {
  Context ctx;
  std::mt19937 rng(11);
  for (int length : {1, 2, 5, 8, 17}) {
    CAPTURE(length);
    Vectors v(length, 4, ctx, rng);
    N_VLinearSum(0.7, v.m(0), -1.3, v.m(1), v.m(2));
    N_VLinearSum_Serial(0.7, v.p(0), -1.3, v.p(1), v.p(2));
    check_same(v.m(2), v.p(2), 4.0);
    N_VLinearSum(1.0, v.m(2), 2.5, v.m(1), v.m(2));  // z = x
    N_VLinearSum_Serial(1.0, v.p(2), 2.5, v.p(1), v.p(2));
    check_same(v.m(2), v.p(2), 8.0);
    N_VScale(1.0, v.m(0), v.m(3));  // a copy
    N_VScale_Serial(1.0, v.p(0), v.p(3));
    check_same(v.m(3), v.p(3));
    N_VScale(-0.25, v.m(3), v.m(3));
    N_VScale_Serial(-0.25, v.p(3), v.p(3));
    check_same(v.m(3), v.p(3));
    N_VAbs(v.m(1), v.m(3));
    N_VAbs_Serial(v.p(1), v.p(3));
    check_same(v.m(3), v.p(3));
    N_VAddConst(v.m(3), 0.5, v.m(3));
    N_VAddConst_Serial(v.p(3), 0.5, v.p(3));
    check_same(v.m(3), v.p(3), 4.0);
    N_VInv(v.m(3), v.m(2));
    N_VInv_Serial(v.p(3), v.p(2));
    check_same(v.m(2), v.p(2), 4.0);
    N_VProd(v.m(0), v.m(1), v.m(2));
    N_VProd_Serial(v.p(0), v.p(1), v.p(2));
    check_same(v.m(2), v.p(2), 4.0);
    N_VConst(-3.25, v.m(2));
    N_VConst_Serial(-3.25, v.p(2));
    check_same(v.m(2), v.p(2));

    std::vector<double> a = {0.5, -2.0};
    N_Vector ym[2] = {v.m(1), v.m(2)}, yp[2] = {v.p(1), v.p(2)};
    CHECK(N_VScaleAddMulti(2, a.data(), v.m(0), ym, ym) == 0);  // Z = Y
    CHECK(N_VScaleAddMulti_Serial(2, a.data(), v.p(0), yp, yp) == 0);
    check_same(v.m(1), v.p(1), 8.0);
    check_same(v.m(2), v.p(2), 8.0);

    N_VAbs(v.m(1), v.m(3));  // positive weights
    N_VAbs_Serial(v.p(1), v.p(3));
    const double norm = N_VWrmsNorm_Serial(v.p(0), v.p(3));
    CHECK(N_VWrmsNorm(v.m(0), v.m(3)) == doctest::Approx(norm).epsilon(1e-14));
    CHECK(N_VWSqrSumLocal(v.m(0), v.m(3)) ==
          doctest::Approx(N_VWSqrSumLocal_Serial(v.p(0), v.p(3))).epsilon(1e-14));
    CHECK(N_VMaxNorm(v.m(0)) == N_VMaxNorm_Serial(v.p(0)));
  }
}
