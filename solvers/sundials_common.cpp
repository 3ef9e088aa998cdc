#include "solvers/sundials_common.hpp"

#include <cstdio>
#include <cstdlib>

#include "framework/error.hpp"
#include "solvers/serial_vector_kernels.hpp"

namespace piezosim::sundials {

Context::Context() {
  if (sundials_compat::create_context(&ctx_) != 0 || ctx_ == nullptr) {
    throw SolverError(0.0, "SUNContext_Create", "SUN_ERR_CONTEXT", "cannot create the context");
  }
}

Context::~Context() {
  if (ctx_ != nullptr) SUNContext_Free(&ctx_);
}

Vector make_vector(int size, SUNContext ctx) {
  Vector v(N_VNew_Serial(static_cast<sunindextype>(size), ctx));
  if (!v) throw SolverError(0.0, "N_VNew_Serial", "NULL", "cannot allocate the state vector");
  N_VConst(0.0, v.get());
  // Fused operations turn each stage's sum Σ aᵢⱼ kⱼ into one loop instead of a chain of
  // N_VLinearSum calls; off by default in SUNDIALS, they halve ERKStep's vector work on small
  // systems. Vectors cloned from this one (the stepper's stages) inherit the setting.
  if (N_VEnableFusedOps_Serial(v.get(), SUNTRUE) != 0) {
    throw SolverError(0.0, "N_VEnableFusedOps_Serial", "FAIL",
                      "cannot enable fused vector operations");
  }
  install_serial_vector_kernels(v.get());
  return v;
}

ErrorSink::ErrorSink() {
  // Failure messages are built while a step fails; having room already keeps the common case of
  // a short message free of allocation inside the C callback.
  message_.reserve(512);
}

void ErrorSink::handle(int error_code, const char* /*module*/, const char* function, char* msg,
                       void* sink) noexcept {
  if (error_code == sundials_compat::kWarningCode || sink == nullptr) return;
  auto& self = *static_cast<ErrorSink*>(sink);
  try {
    // One failing Evolve can report several errors (an inner stepper, then MRIStep); keep all.
    if (!self.message_.empty()) self.message_ += "; ";
    if (function != nullptr) {
      self.message_ += function;
      self.message_ += ": ";
    }
    if (msg != nullptr) self.message_ += msg;
  } catch (...) {
    // Out of memory while recording a message: the flag still tells what failed.
  }
}

namespace {

// The partition the callback was asked for, with the entries of the other one zeroed when the
// integrator knows the split (see CallbackData::fast_mask).
int call_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user_data, Partition part) noexcept {
  auto& data = *static_cast<CallbackData*>(user_data);
  if (data.pending) return -1;
  try {
    // NV_DATA_S: these are serial vectors (make_vector), read without a call through the table.
    double* dxdt = NV_DATA_S(ydot);
    data.problem->rhs(t, NV_DATA_S(y), dxdt, part);
    if (data.fast_mask != nullptr && part != Partition::kAll) {
      const unsigned char keep = part == Partition::kFast ? 1 : 0;
      for (int i = 0; i < data.size; ++i) {
        if (data.fast_mask[i] != keep) dxdt[i] = 0.0;
      }
    }
    return 0;
  } catch (...) {
    data.pending = std::current_exception();
    return -1;
  }
}

}  // namespace

int rhs_all(sunrealtype t, N_Vector y, N_Vector ydot, void* user_data) noexcept {
  return call_rhs(t, y, ydot, user_data, Partition::kAll);
}

int rhs_slow(sunrealtype t, N_Vector y, N_Vector ydot, void* user_data) noexcept {
  return call_rhs(t, y, ydot, user_data, Partition::kSlow);
}

int rhs_fast(sunrealtype t, N_Vector y, N_Vector ydot, void* user_data) noexcept {
  return call_rhs(t, y, ydot, user_data, Partition::kFast);
}

int roots(sunrealtype t, N_Vector y, sunrealtype* g, void* user_data) noexcept {
  auto& data = *static_cast<CallbackData*>(user_data);
  if (data.pending) return -1;
  try {
    data.problem->roots(t, N_VGetArrayPointer(y), g);
    return 0;
  } catch (...) {
    data.pending = std::current_exception();
    return -1;
  }
}

void throw_solver_error(int flag, const char* call, double time, const ErrorSink& sink,
                        FlagNameFn flag_name) {
  std::string name;
  if (flag_name != nullptr) {
    std::unique_ptr<char, decltype(&std::free)> text(flag_name(flag), &std::free);
    if (text) name = text.get();
  }
  if (name.empty() || name == "NONE") name = "flag " + std::to_string(flag);
  throw SolverError(time, call, std::move(name), sink.message());
}

void check_created(const void* object, const char* call, const ErrorSink& sink) {
  if (object == nullptr) throw SolverError(0.0, call, "NULL", sink.message());
}

std::string format_number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

std::string tolerances_text(const SolverSettings& settings, bool with_max_step) {
  std::string text =
      "rtol=" + format_number(settings.rtol) + ", atol=" + format_number(settings.atol);
  if (with_max_step && settings.max_step > 0.0) {
    text += ", max_step=" + format_number(settings.max_step);
  }
  return text;
}

}  // namespace piezosim::sundials
