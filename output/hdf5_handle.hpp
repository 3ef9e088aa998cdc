// RAII ownership of an HDF5 identifier (hid_t).
//
// Deliberately free of <hdf5.h>: hdf5_log.hpp is included by the engine, and pulling the whole
// HDF5 C API (and its include-directory requirements) into every engine translation unit would
// be a needless coupling. hid_t is int64_t and herr_t is int since HDF5 1.10; hdf5_log.cpp
// static_asserts that, so a mismatch is a compile error, not a silent truncation.
#pragma once

#include <cstdint>
#include <utility>

namespace piezosim {

/// Owns one HDF5 id and closes it with the matching H5*close function (H5Dclose, H5Fclose, ...).
/// Move-only; an empty handle holds -1.
class H5Id {
 public:
  using CloseFn = int (*)(std::int64_t);

  H5Id() = default;
  H5Id(std::int64_t id, CloseFn close) noexcept : id_(id), close_(close) {}
  ~H5Id() { reset(); }

  H5Id(H5Id&& other) noexcept
      : id_(std::exchange(other.id_, -1)), close_(std::exchange(other.close_, nullptr)) {}
  H5Id& operator=(H5Id&& other) noexcept {
    if (this != &other) {
      reset();
      id_ = std::exchange(other.id_, -1);
      close_ = std::exchange(other.close_, nullptr);
    }
    return *this;
  }
  H5Id(const H5Id&) = delete;
  H5Id& operator=(const H5Id&) = delete;

  std::int64_t get() const noexcept { return id_; }
  bool valid() const noexcept { return id_ >= 0; }
  explicit operator bool() const noexcept { return valid(); }

  /// Closes the id now. Returns the close function's status (negative on failure; 0 when the
  /// handle was empty), so that callers who care (H5Fclose) can check it; the destructor cannot.
  int reset() noexcept {
    int status = 0;
    if (id_ >= 0 && close_ != nullptr) status = close_(id_);
    id_ = -1;
    close_ = nullptr;
    return status;
  }

 private:
  std::int64_t id_ = -1;
  CloseFn close_ = nullptr;
};

}  // namespace piezosim
