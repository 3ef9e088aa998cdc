// Images that blocks report at the end of a run (afm.image): the 2-D counterpart of a metric.
// A MetricSink that also keeps images derives from ImageSink as well; a block's report() hands
// its image to the sink it is given when that sink is one (`dynamic_cast<ImageSink*>`), so
// that the report path of block.hpp serves both without a change to the block API. The
// engine's collecting sink is one and passes the images on to a log that is one too
// (output/hdf5_log.hpp: /images/<block>, docs/postprocessing.md).
//
// A leaf: the standard library only, so that output/ implements it without including the rest
// of framework/.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace piezosim {

/// A 2-D array a block computed over the run, with its pixel centres.
struct ImageValue {
  std::string block;
  std::string plot;                 ///< attribute `plot` of its group ("afm_image")
  std::vector<double> x;            ///< the nx column (pixel) centres
  std::vector<double> y;            ///< the ny row centres
  std::vector<double> image;        ///< ny × nx, row-major (row j at y[j])
  std::vector<std::int64_t> count;  ///< ny × nx: the samples behind each value
  std::string x_unit;
  std::string y_unit;
  std::string unit;  ///< of the values
};

/// Receives images (alongside metrics, from Block::report).
class ImageSink {
 public:
  virtual ~ImageSink() = default;
  virtual void image(const ImageValue& image) = 0;

 protected:
  ImageSink() = default;
  ImageSink(const ImageSink&) = default;
  ImageSink& operator=(const ImageSink&) = default;
};

}  // namespace piezosim
