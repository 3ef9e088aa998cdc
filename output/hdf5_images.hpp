// Internal to output/: /images/<block>/ of a run file (the images blocks report at the end of a
// run, ImageValue in framework/image_sink.hpp), laid out as docs/postprocessing.md states. Used by
// hdf5_log.cpp when it closes the file. Include only from output/*.cpp: it includes <hdf5.h>.
#pragma once

#include <string>
#include <vector>

#include "framework/image_sink.hpp"
#include "output/hdf5_support.hpp"

namespace piezosim::hdf5 {

/// Writes /images/<block>/{image, count, x, y} for each image into the open `file`: image and
/// count ny × nx with y (dim 0) and x (dim 1) attached as dimension scales, `plot` on the group.
/// Nothing (not even /images) when `images` is empty. `failure` names the file in messages.
/// @throws Error when an image's sizes disagree, a block is given twice, or HDF5 fails.
void write_images(hid_t file, const std::vector<ImageValue>& images, const Failure& failure);

}  // namespace piezosim::hdf5
