// Runs the piezosim executable and captures its exit status and output.
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "support/build_paths.hpp"

// Whether this build runs under AddressSanitizer: g++ defines __SANITIZE_ADDRESS__, clang
// answers __has_feature(address_sanitizer) instead.
#if defined(__SANITIZE_ADDRESS__)
#define PZ_TEST_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define PZ_TEST_UNDER_ASAN 1
#endif
#endif

namespace piezosim::testing {

struct CliResult {
  int status = -1;
  std::string output;  ///< stdout and stderr together
};

/// Runs `cmd` in the shell; stdout and stderr together.
inline CliResult run_shell(const std::string& cmd) {
  CliResult r;
  FILE* pipe = popen((cmd + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return r;
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), buf.size(), pipe) != nullptr) r.output += buf.data();
  const int raw = pclose(pipe);
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  return r;
}

/// `args` is appended to the executable path as is (quote what needs quoting).
inline CliResult run_cli(const std::string& args) {
  return run_shell("\"" + cli_path() + "\" " + args);
}

/// Why `mpirun -n 2 piezosim COMMAND` cannot share work between ranks here (no mpirun, or a
/// piezosim built without MPI: `COMMAND --help` says "MPI: yes" when it can), or "".
inline std::string mpi_missing(const std::string& command) {
  if (run_shell("command -v mpirun").status != 0) return "no mpirun";
  if (run_cli(command + " --help").output.find("MPI: yes") == std::string::npos) {
    return "piezosim built without MPI";
  }
  return "";
}

/// `mpirun -n RANKS piezosim ARGS` (as root too, more ranks than cores allowed).
inline CliResult run_mpi(int ranks, const std::string& args) {
  return run_shell("mpirun --allow-run-as-root --oversubscribe -n " + std::to_string(ranks) +
                   " \"" + cli_path() + "\" " + args);
}

/// run_cli with the process' address space capped at `megabytes` (ulimit -v): a limit that is
/// checked before allocating passes, an attempt to allocate terabytes fails. Under AddressSanitizer
/// (which reserves terabytes of shadow memory) the cap is left out.
inline CliResult run_cli_capped(const std::string& args, int megabytes) {
#if defined(PZ_TEST_UNDER_ASAN)
  (void)megabytes;
  return run_cli(args);
#else
  return run_shell("ulimit -v " + std::to_string(megabytes * 1024) + "; \"" + cli_path() + "\" " +
                   args);
#endif
}

/// run_cli(args) in the background, sent SIG`signal` ("INT", "TERM") after `seconds`: its exit
/// status (-1 when the signal killed it instead of being handled) and output.
inline CliResult run_cli_signalled(const std::string& args, const std::string& signal,
                                   double seconds) {
  // sh's status is the command's (wait); one killed by the signal is 128 + its number there.
  return run_shell("\"" + cli_path() + "\" " + args + " 2>&1 & pid=$!; sleep " +
                   std::to_string(seconds) + "; kill -" + signal + " $pid; wait $pid");
}

/// A fresh temporary directory, removed when the object dies.
class TempDir {
 public:
  TempDir() {
    std::string templ = (std::filesystem::temp_directory_path() / "piezosim_test_XXXXXX").string();
    path_ = mkdtemp(templ.data());
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(file(name)) << text;
    return file(name);
  }

 private:
  std::filesystem::path path_;
};

inline std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

}  // namespace piezosim::testing
