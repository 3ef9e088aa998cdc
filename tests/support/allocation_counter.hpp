// Counts heap allocations made through the global operator new (the test binary replaces it in
// allocation_counter.cpp), to check that evaluation calls allocate nothing per step (DESIGN §6).
// Eigen allocates through malloc, not operator new: it is not counted.
#pragma once

#include <cstdint>

namespace piezosim::testing {

/// Total calls of the replaced operator new / new[] since the program started.
std::int64_t allocation_count();

/// Allocations made since construction.
class AllocationCounter {
 public:
  AllocationCounter() : start_(allocation_count()) {}
  std::int64_t count() const { return allocation_count() - start_; }

 private:
  std::int64_t start_;
};

}  // namespace piezosim::testing
