// `piezosim graph FILE [-o OUT.dot|OUT.svg|OUT.png] [--set …]`: the diagram as Graphviz DOT
// (framework/diagram_graph.hpp), on stdout or in OUT; .svg and .png are rendered by Graphviz's
// `dot`, run as a separate program.
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "framework/cli/command_line.hpp"
#include "framework/cli/commands.hpp"
#include "framework/cli/exit_codes.hpp"
#include "framework/diagram_graph.hpp"
#include "framework/scenario.hpp"

extern char** environ;

namespace piezosim::cli {

namespace {

/// `program` found on the PATH, or "".
std::string on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::string dirs = path == nullptr ? "" : path;
  std::size_t start = 0;
  while (start <= dirs.size()) {
    const std::size_t end = std::min(dirs.find(':', start), dirs.size());
    const std::filesystem::path candidate =
        std::filesystem::path(dirs.substr(start, end - start)) / program;
    if (end > start && access(candidate.c_str(), X_OK) == 0) return candidate.string();
    start = end + 1;
  }
  return "";
}

int user_error(const std::string& what, const std::string& hint) {
  std::cerr << "piezosim: error: " << what << "\n  hint: " << hint << "\n";
  return kExitUser;
}

/// Runs `dot -T<format> -o out dot_file`; its exit status (-1 when it could not be run).
int run_dot(const std::string& dot, const std::string& format, const std::string& out,
            const std::string& dot_file) {
  std::string t = "-T" + format;
  std::string o = out;
  std::string in = dot_file;
  std::string prog = dot;
  std::string dash_o = "-o";
  char* argv[] = {prog.data(), t.data(), dash_o.data(), o.data(), in.data(), nullptr};
  pid_t pid = 0;
  if (posix_spawn(&pid, dot.c_str(), nullptr, nullptr, argv, environ) != 0) return -1;
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

int command_graph(const std::vector<std::string>& args) {
  const auto app = make_command(
      "graph",
      "The block diagram as Graphviz DOT (on stdout without -o); .svg and .png are rendered by\n"
      "Graphviz's `dot`. Subsystems are clusters, algebraic loops red, discrete blocks marked\n"
      "with their rate.");
  std::string file;
  std::string output;
  std::vector<std::string> overrides;
  std::vector<std::string> plugins;
  app->add_option("FILE", file, "the scenario (.toml)")->required();
  app->add_option("-o,--output", output, "write the diagram here (.dot, .svg or .png)")
      ->type_name("OUT");
  add_set_option(*app, overrides);
  add_plugin_option(*app, plugins);
  if (const auto status = parse_command_line(*app, args)) return *status;
  if (const auto status = load_plugins(plugins)) return *status;
  const std::string ext = std::filesystem::path(output).extension().string();
  if (!output.empty() && ext != ".dot" && ext != ".svg" && ext != ".png") {
    return user_error("graph writes .dot, .svg or .png, not '" + output + "'",
                      "name the output OUT.dot (Graphviz text), OUT.svg or OUT.png");
  }
  DiagramDot graph;
  try {
    graph = diagram_dot(load_scenario(file, overrides));
  } catch (const UserError& e) {
    std::cerr << e.what() << "\n";
    return kExitUser;
  }
  if (!graph.loop_error.empty()) {
    print_warning("the diagram has an algebraic loop, drawn in red; `piezosim run` refuses it:\n" +
                  graph.loop_error);
  }
  if (output.empty()) {
    std::cout << graph.dot;
    return kExitOk;
  }
  const std::string dot_file = ext == ".dot" ? output : output + ".dot.tmp";
  {
    std::ofstream os(dot_file, std::ios::binary);
    os << graph.dot;
    if (!os) {
      return user_error("cannot write '" + dot_file + "'",
                        "check that the folder exists and is writable");
    }
  }
  if (ext == ".dot") return kExitOk;
  const std::string dot = on_path("dot");
  if (dot.empty()) {
    std::remove(dot_file.c_str());
    return user_error("rendering " + output + " needs Graphviz's `dot`, which is not on the PATH",
                      "install Graphviz (Debian: apt-get install graphviz), or write the DOT "
                      "text with -o " +
                          std::filesystem::path(output).replace_extension(".dot").string());
  }
  const int status = run_dot(dot, ext.substr(1), output, dot_file);
  std::remove(dot_file.c_str());
  if (status != 0) {
    return user_error(
        "`dot` failed to render " + output + " (status " + std::to_string(status) + ")",
        "write the DOT text with -o OUT.dot and run dot on it to see why");
  }
  return kExitOk;
}

}  // namespace piezosim::cli
