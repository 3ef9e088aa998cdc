// Text generated from the registry: `piezosim blocks`, `piezosim describe TYPE` and
// docs/blocks.md all come from here, so they cannot disagree.
#pragma once

#include <string>

#include "framework/block.hpp"

namespace piezosim {

/// One line per registered type: "type  doc", sorted.
std::string block_list_text();
/// Ports and parameters of one type, with units, defaults, ranges and docs.
std::string describe_text(const BlockDescription& d);
/// The [solver] keys.
std::string solver_keys_text();
/// docs/blocks.md: the whole block reference in Markdown.
std::string blocks_markdown();

}  // namespace piezosim
