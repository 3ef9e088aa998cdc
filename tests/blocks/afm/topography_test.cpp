#include <doctest/doctest.h>

#include <hdf5.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "support/block_harness.hpp"

namespace {
using piezosim::testing::BlockHarness;
using piezosim::testing::parameter_error;
using V = std::vector<double>;
namespace fs = std::filesystem;

fs::path temp_dir() {
  const fs::path dir = fs::temp_directory_path() / "piezosim_topography_test";
  fs::create_directories(dir);
  return dir;
}

std::string write_file(const std::string& name, const std::string& text) {
  const fs::path path = temp_dir() / name;
  std::ofstream(path) << text;
  return path.string();
}

double z_at(BlockHarness& h, double x, double y) {
  h.set_input("x", x);
  h.set_input("y", y);
  h.eval(0.0);
  return h.out("z");
}

// A bilinear surface, which bilinear interpolation reproduces exactly between nodes.
double plane(double x, double y) { return 1e-7 + 3e-3 * x - 2e-3 * y + 40.0 * x * y; }

// The 3 × 4 map of plane() on the nodes of [0, 3e-6] × [1e-6, 3e-6], row j at y_j.
std::vector<double> plane_nodes() {
  std::vector<double> z;
  for (int j = 0; j < 3; ++j) {
    for (int i = 0; i < 4; ++i) z.push_back(plane(1e-6 * i, 1e-6 + 1e-6 * j));
  }
  return z;
}
}  // namespace

TEST_CASE("afm.topography: a grating of lines along y, height where u mod pitch < duty·pitch") {
  BlockHarness h("afm.topography", {{"pitch", 4e-6}, {"duty", 0.25}, {"height", 1e-7}});
  CHECK(z_at(h, 0.0, 0.0) == 1e-7);  // a line's rising edge at x = 0
  CHECK(z_at(h, 0.9e-6, 5e-6) == 1e-7);
  CHECK(z_at(h, 1.1e-6, 5e-6) == 0.0);
  CHECK(z_at(h, 3.9e-6, -7e-6) == 0.0);  // z does not depend on y at angle 0
  CHECK(z_at(h, 8.5e-6, 0.0) == 1e-7);   // periodic
  CHECK(z_at(h, -3.5e-6, 0.0) == 1e-7);  // also for negative x
  CHECK(z_at(h, -0.5e-6, 0.0) == 0.0);
  // The area fraction at the height is the duty (a fine even sweep over ten pitches).
  int high = 0;
  const int n = 40000;
  for (int k = 0; k < n; ++k) high += z_at(h, 40e-6 * (k + 0.5) / n, 0.0) > 0.0 ? 1 : 0;
  CHECK(static_cast<double>(high) / n == doctest::Approx(0.25).epsilon(1e-3));
}

TEST_CASE("afm.topography: the grating's angle turns the lines") {
  BlockHarness across("afm.topography", {{"pitch", 2e-6}, {"angle", std::numbers::pi / 2}});
  CHECK(z_at(across, 0.0, 0.5e-6) == 200e-9);     // the default height, Fig. 3.16's steps
  CHECK(z_at(across, 0.0, 1.5e-6) == 0.0);        // angle π/2: z varies with y …
  CHECK(z_at(across, 1.5e-6, 0.5e-6) == 200e-9);  // … and not with x
  // At 45°, u = (x + y)/√2: a point and the one moved along the lines have equal heights.
  BlockHarness diagonal("afm.topography", {{"pitch", 2e-6}, {"angle", std::numbers::pi / 4}});
  for (double s : {0.3e-6, 0.9e-6, 1.7e-6}) {
    CHECK(z_at(diagonal, s, 0.0) == z_at(diagonal, s - 5e-6, 5e-6));
  }
  const double u = 0.5e-6;  // inside a line, then a half pitch further across
  CHECK(z_at(diagonal, u / std::sqrt(2.0), u / std::sqrt(2.0)) == 200e-9);
  CHECK(z_at(diagonal, (u + 1e-6) / std::sqrt(2.0), (u + 1e-6) / std::sqrt(2.0)) == 0.0);
}

TEST_CASE("afm.topography: a CSV height map is interpolated bilinearly, held outside") {
  std::string csv = "# z (m), row j at y_j\n";
  const std::vector<double> z = plane_nodes();
  for (int j = 0; j < 3; ++j) {
    for (int i = 0; i < 4; ++i) {
      char cell[40];
      std::snprintf(cell, sizeof cell, "%.17g", z[static_cast<std::size_t>(4 * j + i)]);
      csv += std::string(i ? ", " : "") + cell;
    }
    csv += "\n";
  }
  const std::string path = write_file("plane.csv", csv);
  BlockHarness h("afm.topography", {{"pattern", std::string("file")},
                                    {"file", path},
                                    {"x_range", V{0.0, 3e-6}},
                                    {"y_range", V{1e-6, 3e-6}}});
  for (const auto& [x, y] : std::vector<std::pair<double, double>>{
           {0.0, 1e-6}, {3e-6, 3e-6}, {0.37e-6, 1.2e-6}, {2.5e-6, 2.9e-6}, {1e-6, 2e-6}}) {
    CHECK(z_at(h, x, y) == doctest::Approx(plane(x, y)).epsilon(1e-12));
  }
  // Outside the ranges the nearest edge holds.
  CHECK(z_at(h, -1e-6, 1.5e-6) == doctest::Approx(plane(0.0, 1.5e-6)).epsilon(1e-12));
  CHECK(z_at(h, 9e-6, 9e-6) == doctest::Approx(plane(3e-6, 3e-6)).epsilon(1e-12));
  // Between two nodes of a step the height is the linear blend.
  const std::string step = write_file("step.csv", "0, 1e-7\n0, 1e-7\n");
  BlockHarness s("afm.topography", {{"pattern", std::string("file")},
                                    {"file", step},
                                    {"x_range", V{0.0, 1e-6}},
                                    {"y_range", V{0.0, 1e-6}}});
  CHECK(z_at(s, 0.25e-6, 0.6e-6) == doctest::Approx(0.25e-7).epsilon(1e-12));
}

TEST_CASE("afm.topography: an HDF5 dataset as the height map (file.h5:/dataset)") {
  const std::string path = (temp_dir() / "map.h5").string();
  const std::vector<double> z = plane_nodes();
  {
    const hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    REQUIRE(f >= 0);
    const hid_t g = H5Gcreate2(f, "maps", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    const hsize_t dims[2] = {3, 4};
    const hid_t space = H5Screate_simple(2, dims, nullptr);
    const hid_t ds =
        H5Dcreate2(g, "z", H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    REQUIRE(H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, z.data()) >= 0);
    H5Dclose(ds);
    H5Sclose(space);
    H5Gclose(g);
    H5Fclose(f);
  }
  BlockHarness h("afm.topography", {{"pattern", std::string("file")},
                                    {"file", path + ":/maps/z"},
                                    {"x_range", V{0.0, 3e-6}},
                                    {"y_range", V{1e-6, 3e-6}}});
  CHECK(z_at(h, 1.3e-6, 2.7e-6) == doctest::Approx(plane(1.3e-6, 2.7e-6)).epsilon(1e-12));
  CHECK(z_at(h, 2.2e-6, 1.1e-6) == doctest::Approx(plane(2.2e-6, 1.1e-6)).epsilon(1e-12));
  const auto missing = parameter_error("afm.topography", {{"pattern", std::string("file")},
                                                          {"file", path + ":/maps/nothing"},
                                                          {"x_range", V{0.0, 3e-6}},
                                                          {"y_range", V{1e-6, 3e-6}}});
  CHECK(missing.parameter() == "file");
  CHECK(missing.message().find("/maps/nothing") != std::string::npos);
}

TEST_CASE("afm.topography: mistakes are parameter errors naming the parameter and the line") {
  CHECK(parameter_error("afm.topography", {}).parameter() == "pitch");
  CHECK(parameter_error("afm.topography", {{"pitch", 1e-6}, {"file", std::string("a.csv")}})
            .parameter() == "file");
  CHECK(parameter_error("afm.topography", {{"pattern", std::string("file")},
                                           {"x_range", V{0.0, 1e-6}},
                                           {"y_range", V{0.0, 1e-6}}})
            .parameter() == "file");
  const std::string ragged = write_file("ragged.csv", "1, 2, 3\n\n4, 5\n");
  const auto e = parameter_error("afm.topography", {{"pattern", std::string("file")},
                                                    {"file", ragged},
                                                    {"x_range", V{0.0, 1e-6}},
                                                    {"y_range", V{0.0, 1e-6}}});
  CHECK(e.parameter() == "file");
  CHECK(e.message().find("ragged.csv:3") != std::string::npos);
  const std::string text = write_file("text.csv", "1, 2\n3, x\n");
  const auto t = parameter_error("afm.topography", {{"pattern", std::string("file")},
                                                    {"file", text},
                                                    {"x_range", V{0.0, 1e-6}},
                                                    {"y_range", V{0.0, 1e-6}}});
  CHECK(t.message().find("text.csv:2: field 2 'x'") != std::string::npos);
  const std::string ok = write_file("ok.csv", "1, 2\n3, 4\n");
  CHECK(parameter_error("afm.topography",
                        {{"pattern", std::string("file")}, {"file", ok}, {"x_range", V{0.0, 1e-6}}})
            .parameter() == "y_range");
}
