// The block diagram of a scenario as a picture: Graphviz DOT text for `piezosim graph`
// (issue #12, "Seeing the diagram").
#pragma once

#include <string>

#include "framework/scenario.hpp"

namespace piezosim {

struct DiagramDot {
  std::string dot;  ///< the DOT text
  /// When the diagram has an algebraic loop (drawn in red): the builder's message about it.
  std::string loop_error;
};

/// The DOT text of `sc`'s diagram: one node per block (name, type; discrete blocks with their
/// rate), one edge per connection labelled "output → input", the blocks of each subsystem in a
/// cluster, the blocks of an algebraic loop in red. A diagram that Diagram::build refuses for
/// an algebraic loop is still drawn; any other error of the build is thrown.
/// @throws ScenarioError.
DiagramDot diagram_dot(const Scenario& sc);

}  // namespace piezosim
