// The closed loop most tests run, as scenario text: trajectory.sine "ref" → control.pid "pid"
// (50 µs) → plant.second_order "stage", fed back to the controller. One fixture instead of a
// pasted copy per test; the knobs are what the tests vary. Tables are separated by a blank line,
// so the text of the defaults (plus `solver` and `log`) is, line for line, the one the
// scenario-error tests locate their errors in.
#pragma once

#include <string>

namespace piezosim::testing {

struct PidLoop {
  std::string t_end = "0.01";  ///< [simulation] t_end, s
  std::string solver = {};     ///< [solver] lines; none when empty
  std::string reference = "amplitude = 1e-6\nfrequency = 50.0";  ///< ref's parameters
  std::string gains = "kp = 1.0";                 ///< pid's parameters after its period
  std::string stage = "wn = 2700.0\nzeta = 0.3";  ///< stage's parameters
  std::string blocks = {};         ///< further [[block]] tables (pid_loop_block), after the stage
  std::string setpoint = "ref.y";  ///< what pid.r reads
  std::string connections = {};    ///< further [connections] lines
  std::string log = {};
  // (Every member has an initializer, so a designated initializer may leave any of them out.) ///<
  // [log] lines (and any tables after them); no [log] when empty

  std::string text() const {
    std::string s = "[simulation]\nt_end = " + t_end + "\n";
    if (!solver.empty()) s += "\n[solver]\n" + lines(solver);
    s += "\n[[block]]\nname = \"ref\"\ntype = \"trajectory.sine\"\n" + lines(reference);
    s += "\n[[block]]\nname = \"pid\"\ntype = \"control.pid\"\nperiod = 50e-6\n" + lines(gains);
    s += "\n[[block]]\nname = \"stage\"\ntype = \"plant.second_order\"\n" + lines(stage);
    s += blocks;
    s +=
        "\n[connections]\npid.r = \"" + setpoint + "\"\npid.y = \"stage.y\"\nstage.u = \"pid.u\"\n";
    s += lines(connections);
    if (!log.empty()) s += "\n[log]\n" + lines(log);
    return s;
  }

 private:
  /// `text` ending in a newline (empty stays empty).
  static std::string lines(const std::string& text) {
    return text.empty() || text.back() == '\n' ? text : text + "\n";
  }
};

/// One more [[block]] table for PidLoop::blocks: `parameters` are its lines after name and type.
inline std::string pid_loop_block(const std::string& name, const std::string& type,
                                  const std::string& parameters = "") {
  std::string s = "\n[[block]]\nname = \"" + name + "\"\ntype = \"" + type + "\"\n" + parameters;
  return parameters.empty() || parameters.back() == '\n' ? s : s + "\n";
}

}  // namespace piezosim::testing
