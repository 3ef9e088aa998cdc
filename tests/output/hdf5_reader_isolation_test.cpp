// Hdf5Reader's two isolations (output/hdf5_reader.hpp): the reading process piezosim-hdf5-reader
// gives what HDF5 in this process gives, value for value and error for error, and whatever
// happens to it — it crashes, stops, is missing, says nothing — is an Error naming the file.
// (HDF5 1.10.8's own crash on a corrupt local heap, the reason for it, is pinned in
// tests/framework/fuzz_regressions_test.cpp.)
#include <doctest/doctest.h>
#include <fcntl.h>
#include <hdf5.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "framework/error.hpp"
#include "output/hdf5_handle.hpp"
#include "output/hdf5_log.hpp"
#include "output/hdf5_reader.hpp"
#include "support/cli.hpp"

using piezosim::Error;
using piezosim::Hdf5Isolation;
using piezosim::Hdf5Matrix;
using piezosim::Hdf5Reader;

namespace {

/// A run file: a/x (width 1) and a/v (width 3) on one time axis, the status attribute at close.
std::string write_run_file(const piezosim::testing::TempDir& dir) {
  const std::string path = dir.file("run.h5");
  piezosim::Hdf5Log log(path, "t_end = 1\n");
  const int axis = log.add_time_axis("main");
  const int x = log.add_signal(piezosim::LoggedSignal{"a", "x", "math.gain", "m", 1, 0.0, axis});
  const int v = log.add_signal(piezosim::LoggedSignal{"a", "v", "math.mux", "V", 3, 0.0, axis});
  log.begin();
  for (int k = 0; k < 50; ++k) {
    const double t = 1e-3 * k;
    const double xs[1] = {t * t};
    const double vs[3] = {t, -2.0 * t, 1.0 / (1.0 + t)};
    log.append_time(axis, t);
    log.append_row(x, xs);
    log.append_row(v, vs);
    log.flush_if_full();
  }
  log.close({}, {});
  return path;
}

/// `dataset` of n values v_i = sin(i)·10^(i mod 7) in a new file at `path`, contiguous.
void write_values(const std::string& path, const std::string& dataset, std::size_t n) {
  std::vector<double> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = std::sin(static_cast<double>(i)) * std::pow(10, i % 7);
  const piezosim::H5Id file(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT),
                            H5Fclose);
  REQUIRE(file.get() >= 0);
  const hsize_t dims[1] = {n};
  const piezosim::H5Id space(H5Screate_simple(1, dims, nullptr), H5Sclose);
  const piezosim::H5Id ds(H5Dcreate2(file.get(), dataset.c_str(), H5T_IEEE_F64LE, space.get(),
                                     H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                          H5Dclose);
  REQUIRE(ds.get() >= 0);
  REQUIRE(H5Dwrite(ds.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) >= 0);
}

/// The message of the Error `f` throws ("" and a failed check when it throws none).
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  FAIL("no Error thrown");
  return {};
}

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

/// Sets PIEZOSIM_HDF5_READER for one scope.
class HelperProgram {
 public:
  explicit HelperProgram(const std::string& program) {
    setenv("PIEZOSIM_HDF5_READER", program.c_str(), 1);
  }
  ~HelperProgram() { unsetenv("PIEZOSIM_HDF5_READER"); }
  HelperProgram(const HelperProgram&) = delete;
  HelperProgram& operator=(const HelperProgram&) = delete;
};

/// An executable shell script standing in for the helper (its socket is fd 0).
std::string script(const piezosim::testing::TempDir& dir, const std::string& name,
                   const std::string& body) {
  const std::string path = dir.write(name, "#!/bin/sh\n" + body + "\n");
  REQUIRE(chmod(path.c_str(), 0755) == 0);
  return path;
}

}  // namespace

TEST_CASE("Hdf5Reader: the reading process returns what HDF5 in this process returns") {
  const piezosim::testing::TempDir dir;
  const std::string path = write_run_file(dir);
  Hdf5Reader helper(path, Hdf5Isolation::helper);
  Hdf5Reader direct(path, Hdf5Isolation::in_process);

  CHECK(helper.datasets("/") == direct.datasets("/"));
  CHECK(helper.datasets("/no/such/group").empty());
  std::vector<std::string> numeric = direct.datasets("/signals");
  const std::vector<std::string> axes = direct.datasets("/time");
  REQUIRE(numeric.size() == 2);
  REQUIRE(axes.size() == 1);
  CHECK(helper.datasets("/signals") == numeric);
  numeric.insert(numeric.end(), axes.begin(), axes.end());
  for (const std::string& d : numeric) {
    CAPTURE(d);
    CHECK(helper.has_dataset(d));
    const Hdf5Matrix a = helper.read(d);
    const Hdf5Matrix b = direct.read(d);
    CHECK(a.rows == b.rows);
    CHECK(a.cols == b.cols);
    CHECK(a.data == b.data);  // the doubles' bits cross the socket unchanged
  }
  const Hdf5Matrix v = helper.read("/signals/a/v");
  REQUIRE(v.rows == 50);
  REQUIRE(v.cols == 3);
  CHECK(v.at(49, 1) == -2.0 * 49e-3);
  CHECK_FALSE(helper.has_dataset("/signals/a"));  // a group
  CHECK_FALSE(helper.has_dataset("/signals/nope"));
  CHECK(helper.dimension_scale("/signals/a/x", 0) == direct.dimension_scale("/signals/a/x", 0));
  CHECK_FALSE(helper.dimension_scale("/signals/a/x", 0).empty());
  CHECK(helper.string_attribute("/meta", "status") == direct.string_attribute("/meta", "status"));
  CHECK(helper.string_attribute("/meta", "status") == "complete");
  CHECK(helper.string_attribute("/meta", "no_such_attribute").empty());

  // The helper's errors are the same text, thrown here; the reader goes on afterwards.
  const std::string missing = error_of([&] { helper.read("/signals/nope"); });
  CHECK(missing == error_of([&] { direct.read("/signals/nope"); }));
  CHECK(has(missing, "run.h5"));
  const std::string too_many = error_of([&] { helper.read("/signals/a/v", 10); });
  CHECK(too_many == error_of([&] { direct.read("/signals/a/v", 10); }));
  CHECK(has(too_many, "50 × 3 values, more than the 10"));
  CHECK(error_of([&] { helper.read("/scenario"); }) ==
        error_of([&] { direct.read("/scenario"); }));  // a string
  CHECK(helper.read("/signals/a/x").rows == 50);

  // The reading process ends cleanly (status 0: in the asan build, no sanitizer or leak report).
  CHECK_NOTHROW(helper.close());
  CHECK_NOTHROW(direct.close());
  CHECK(has(error_of([&] { helper.read("/signals/a/x"); }), "read after close()"));
  CHECK_NOTHROW(helper.close());  // a second close does nothing

  const std::string absent = dir.file("absent.h5");
  CHECK(error_of([&] { Hdf5Reader r(absent, Hdf5Isolation::helper); }) ==
        error_of([&] { Hdf5Reader r(absent, Hdf5Isolation::in_process); }));
  const std::string text = dir.write("text.h5", "not HDF5\n");
  CHECK(has(error_of([&] { Hdf5Reader r(text); }), "is not an HDF5 file"));
}

TEST_CASE("Hdf5Reader: a table far larger than a socket's buffer arrives whole") {
  const piezosim::testing::TempDir dir;
  const std::string path = dir.file("big.h5");
  const std::size_t n = 3'000'001;  // 24 MB
  write_values(path, "/y", n);
  Hdf5Reader reader(path, Hdf5Isolation::helper);
  const Hdf5Matrix a = reader.read("/y");
  CHECK_NOTHROW(reader.close());
  const Hdf5Matrix b = Hdf5Reader(path, Hdf5Isolation::in_process).read("/y");
  REQUIRE(a.rows == n);
  CHECK(a.cols == 1);
  CHECK(a.data == b.data);
  CHECK(a.data[n - 1] == std::sin(static_cast<double>(n - 1)) * std::pow(10, (n - 1) % 7));
}

TEST_CASE("Hdf5Reader: readers in several threads each have their own reading process") {
  // The sockets are close-on-exec: a helper started by one thread holding another's socket
  // would keep that one from ever seeing its end, and the reader's destructor would wait forever.
  const piezosim::testing::TempDir dir;
  const std::string path = dir.file("t.h5");
  write_values(path, "/y", 20'000);
  const std::vector<double> expected = Hdf5Reader(path, Hdf5Isolation::in_process).read("/y").data;
  std::vector<int> ok(4, 0);
  std::vector<std::thread> threads;
  for (int i = 0; i < 4; ++i) {
    threads.emplace_back([&, i] {
      for (int k = 0; k < 5; ++k) {
        Hdf5Reader r(path);
        const bool same = r.read("/y").data == expected;
        r.close();
        if (same) ++ok[static_cast<std::size_t>(i)];
      }
    });
  }
  for (std::thread& t : threads) t.join();
  CHECK(ok == std::vector<int>(4, 5));
}

TEST_CASE("Hdf5Reader: a reading process that fails is an Error naming the file") {
  const piezosim::testing::TempDir dir;
  const std::string path = write_run_file(dir);

  SUBCASE("missing") {
    const HelperProgram p(dir.file("no-such-helper"));
    const std::string e = error_of([&] { Hdf5Reader r(path); });
    CHECK(has(e, "run.h5"));
    CHECK(has(e, "cannot start"));
    CHECK(has(e, "PIEZOSIM_HDF5_READER"));
  }
  SUBCASE("crashes before it answers") {
    const HelperProgram p(script(dir, "segv.sh", "kill -SEGV $$"));
    const std::string e = error_of([&] { Hdf5Reader r(path); });
    CHECK(has(e, "HDF5 file '" + path + "'"));
    CHECK(has(e, "HDF5 crashed reading it (SIGSEGV"));
    CHECK(has(e, "the file is corrupt"));
  }
  SUBCASE("stops with a status") {
    const HelperProgram p(script(dir, "stop.sh", "exit 7"));
    CHECK(has(error_of([&] { Hdf5Reader r(path); }), "stopped with status 7"));
  }
  SUBCASE("ends without a word") {
    const HelperProgram p(script(dir, "quiet.sh", "exit 0"));
    CHECK(has(error_of([&] { Hdf5Reader r(path); }), "ended without a reply"));
  }
  SUBCASE("answers nonsense and lingers: stopped, not waited for") {
    // A reply of one byte that is no status, then a process that would sleep for a minute.
    const HelperProgram p(
        script(dir, "odd.sh",
               "printf '\\001\\000\\000\\000\\000\\000\\000\\000\\007' >&0\nexec sleep 60"));
    const std::string e = error_of([&] { Hdf5Reader r(path); });
    CHECK(has(e, "sent a reply that does not parse (and was stopped)"));
  }
  SUBCASE("ends with a status after serving: close() says so, the destructor does not") {
    const std::string body =
        "printf '\\001\\000\\000\\000\\000\\000\\000\\000\\000' >&0\nhead -c 1 >/dev/null\nexit 5";
    const HelperProgram p(script(dir, "late.sh", body));
    Hdf5Reader r(path);
    CHECK(has(error_of([&] { r.close(); }),
              "reading process late.sh ended with status 5 after "
              "reading it"));
    { const Hdf5Reader quiet(path); }  // the destructor: no throw
  }
  SUBCASE("holds none of this process's files") {
    // HDF5 opens files without close-on-exec; a helper holding a run file open would keep its
    // lock alive past this process's close.
    const std::string marker = dir.write("marker.txt", "x");
    const int fd = open(marker.c_str(), O_RDONLY);  // deliberately not O_CLOEXEC
    REQUIRE(fd >= 0);
    const std::string fds = dir.file("fds.txt");
    const HelperProgram p(script(dir, "fds.sh", "ls -l /proc/$$/fd > '" + fds + "'\nexit 3"));
    CHECK(has(error_of([&] { Hdf5Reader r(path); }), "stopped with status 3"));
    close(fd);
    const std::string listing = piezosim::testing::read_text(fds);
    CHECK(has(listing, "socket:"));  // fd 0, as a check that the listing is the helper's
    CHECK_FALSE(has(listing, "marker.txt"));
  }
  SUBCASE("crashes in the middle of a session: that and every later call fail") {
    // Answers the open (length 1, status ok), takes one byte of the first request, dies.
    const HelperProgram p(
        script(dir, "later.sh",
               "printf '\\001\\000\\000\\000\\000\\000\\000\\000\\000' >&0\nhead -c 1 >/dev/null\n"
               "kill -ABRT $$"));
    const Hdf5Reader r(path);
    const std::string e = error_of([&] { r.read("/signals/a/x"); });
    CHECK(has(e, "'/signals/a/x': HDF5 crashed reading it (SIGABRT"));
    CHECK(error_of([&] { r.datasets("/"); }) == e);
  }
}
