// The layout's rules (docs/architecture.md), checked on the sources: HDF5 only in output/,
// SUNDIALS only in solvers/, framework/ outside framework/cli/ includes neither output/ nor a
// concrete block, and no source file outside tests/ is longer than 900 lines.
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include "support/build_paths.hpp"

namespace fs = std::filesystem;

namespace {

struct Source {
  std::string path;  ///< relative to the checkout, e.g. "framework/engine/setup.cpp"
  std::vector<std::string> includes;
  std::size_t lines = 0;
};

/// Every C++ source and header of the project outside tests/ and build folders.
std::vector<Source> project_sources() {
  const fs::path root = piezosim::testing::build_paths().source_dir;
  std::vector<Source> sources;
  for (const char* top : {"framework", "blocks", "solvers", "output", "cmake"}) {
    if (!fs::exists(root / top)) continue;
    for (const auto& e : fs::recursive_directory_iterator(root / top)) {
      const std::string ext = e.path().extension().string();
      if (!e.is_regular_file() || (ext != ".cpp" && ext != ".hpp" && ext != ".h")) continue;
      Source s;
      s.path = fs::relative(e.path(), root).generic_string();
      std::ifstream in(e.path());
      static const std::regex include(R"(^\s*#\s*include\s*[<"]([^>"]+)[>"])");
      for (std::string line; std::getline(in, line);) {
        ++s.lines;
        std::smatch m;
        if (std::regex_search(line, m, include)) s.includes.push_back(m[1]);
      }
      sources.push_back(std::move(s));
    }
  }
  return sources;
}

bool starts_with(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

}  // namespace

TEST_CASE("layout: each library is included only by the part that owns it") {
  const std::vector<Source> sources = project_sources();
  REQUIRE(sources.size() > 100);
  const std::regex hdf5(R"(^(hdf5|H5[A-Za-z_]*)\.h$)");
  const std::regex sundials(
      R"(^(arkode|cvode|ida|kinsol|sundials|nvector|sunmatrix|sunlinsol|sunnonlinsol)/)");
  for (const Source& s : sources) {
    for (const std::string& inc : s.includes) {
      CAPTURE(s.path);
      CAPTURE(inc);
      if (std::regex_search(inc, hdf5)) CHECK(starts_with(s.path, "output/"));
      if (std::regex_search(inc, sundials)) CHECK(starts_with(s.path, "solvers/"));
      if (starts_with(s.path, "framework/") && !starts_with(s.path, "framework/cli/")) {
        CHECK_FALSE(starts_with(inc, "output/"));
        CHECK_FALSE(starts_with(inc, "blocks/"));
      }
    }
  }
}

TEST_CASE("layout: no source file outside tests/ is longer than 900 lines") {
  for (const Source& s : project_sources()) {
    CAPTURE(s.path);
    CHECK(s.lines <= 900);
  }
}
