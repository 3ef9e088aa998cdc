#define DOCTEST_CONFIG_IMPLEMENT
#include <doctest/doctest.h>

#include <cstdlib>

#include "support/skip.hpp"

int main(int argc, char** argv) {
  doctest::Context context(argc, argv);
  const int status = context.run();
  if (context.shouldExit()) return status;
  // Under ctest a skipped case exits with the code ctest reports as skipped (support/skip.hpp).
  const char* skip_code = std::getenv("PZ_SKIP_RETURN_CODE");
  if (status == 0 && skip_code != nullptr && piezosim::testing::skip_requested()) {
    return std::atoi(skip_code);
  }
  return status;
}
