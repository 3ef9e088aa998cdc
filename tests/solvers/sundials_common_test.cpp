// The ARKODE plumbing: error capture, flag checking and the exception-safe callbacks.
#include "solvers/sundials_common.hpp"

#include <arkode/arkode_erkstep.h>
#include <doctest/doctest.h>

#include <stdexcept>

#include "framework/error.hpp"
#include "test_problems.hpp"

using namespace piezosim;
using namespace piezosim::sundials;

TEST_CASE("sundials: ErrorSink keeps errors, drops warnings") {
  ErrorSink sink;
  char warning[] = "t + h = t on the next step";
  ErrorSink::handle(ARK_WARNING, "ARKODE", "arkEvolve", warning, &sink);
  CHECK(sink.message().empty());
  char first[] = "inner failed";
  char second[] = "outer failed";
  ErrorSink::handle(ARK_ERR_FAILURE, "ARKODE", "inner", first, &sink);
  ErrorSink::handle(ARK_INNERSTEP_FAIL, "ARKODE", "outer", second, &sink);
  CHECK(sink.message() == "inner: inner failed; outer: outer failed");
  sink.clear();
  CHECK(sink.message().empty());
}

TEST_CASE("sundials: check_flag throws SolverError with the flag's name and the message") {
  ErrorSink sink;
  CHECK_NOTHROW(check_flag(ARK_SUCCESS, "ERKStepEvolve", 0.0, sink, ERKStepGetReturnFlagName));
  CHECK_NOTHROW(check_flag(ARK_TSTOP_RETURN, "ERKStepEvolve", 0.0, sink, ERKStepGetReturnFlagName));
  char text[] = "mxstep steps taken";
  ErrorSink::handle(ARK_TOO_MUCH_WORK, "ARKODE", "arkEvolve", text, &sink);
  try {
    check_flag(ARK_TOO_MUCH_WORK, "ERKStepEvolve", 1.5, sink, ERKStepGetReturnFlagName);
    FAIL("expected a SolverError");
  } catch (const SolverError& e) {
    CHECK(e.call() == "ERKStepEvolve");
    CHECK(e.flag_name() == "ARK_TOO_MUCH_WORK");
    CHECK(e.solver_message() == "arkEvolve: mxstep steps taken");
    CHECK(e.time() == 1.5);
  }
  // An unknown flag still gets a non-empty name.
  try {
    check_flag(-12345, "X", 0.0, sink, ERKStepGetReturnFlagName);
  } catch (const SolverError& e) {
    CHECK(e.flag_name() == "flag -12345");
  }
}

TEST_CASE("sundials: callbacks park exceptions and report failure to SUNDIALS") {
  Context ctx;
  Vector y = make_vector(2, ctx);
  Vector ydot = make_vector(2, ctx);
  CHECK(N_VGetArrayPointer(y.get())[0] == 0.0);  // created zeroed

  int calls = 0;
  testing::LambdaProblem problem([&](double t, const double*, double* dxdt, Partition) {
    ++calls;
    if (t > 1.0) throw std::runtime_error("boom");
    dxdt[0] = dxdt[1] = 7.0;
  });
  CallbackData data;
  data.problem = &problem;
  data.size = 2;

  CHECK(rhs_all(0.5, y.get(), ydot.get(), &data) == 0);
  CHECK(N_VGetArrayPointer(ydot.get())[1] == 7.0);
  CHECK(rhs_all(2.0, y.get(), ydot.get(), &data) == -1);
  CHECK(data.pending);
  // While an exception waits, the problem is not called again.
  CHECK(rhs_all(0.5, y.get(), ydot.get(), &data) == -1);
  CHECK(calls == 2);
  CHECK_THROWS_WITH_AS(data.rethrow_pending(), "boom", std::runtime_error);
  CHECK_FALSE(data.pending);
  CHECK_NOTHROW(data.rethrow_pending());

  SUBCASE("the fast mask zeroes the other partition") {
    const unsigned char mask[] = {0, 1};  // entry 1 is fast
    data.fast_mask = mask;
    CHECK(rhs_slow(0.5, y.get(), ydot.get(), &data) == 0);
    CHECK(N_VGetArrayPointer(ydot.get())[0] == 7.0);
    CHECK(N_VGetArrayPointer(ydot.get())[1] == 0.0);
    CHECK(rhs_fast(0.5, y.get(), ydot.get(), &data) == 0);
    CHECK(N_VGetArrayPointer(ydot.get())[0] == 0.0);
    CHECK(N_VGetArrayPointer(ydot.get())[1] == 7.0);
  }
}
