// Creating a block instance from a type name and parameter values.
#pragma once

#include <memory>
#include <string>

#include "framework/block.hpp"
#include "framework/registry.hpp"

namespace piezosim {

/// Fills defaults, checks required parameters and ranges, and constructs the block.
/// `params` is completed in place (it must outlive the block only during construction).
/// @throws ParameterError naming the parameter at fault; Error for an unknown type.
std::unique_ptr<Block> make_block(const std::string& type, const std::string& name,
                                  Parameters& params);

}  // namespace piezosim
