// /images/<block>/ of a run file; see hdf5_images.hpp.
#include "output/hdf5_images.hpp"

#include <hdf5_hl.h>

#include <set>
#include <utility>

namespace piezosim::hdf5 {

namespace {

/// A float64 or int64 dataset of rank 1 or 2 written whole (untimed, so that equal content
/// gives equal bytes).
H5Id write_dataset(hid_t group, const std::string& name, const std::string& where, int rank,
                   const hsize_t* dims, hid_t file_type, hid_t memory_type, const void* data,
                   const Failure& failure) {
  H5Id space = failure.own(H5Screate_simple(rank, dims, nullptr), H5Sclose,
                           "cannot create the dataspace of " + where);
  H5Id dcpl = failure.untimed_plist(H5P_DATASET_CREATE);
  H5Id dataset = failure.own(
      H5Dcreate2(group, name.c_str(), file_type, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT),
      H5Dclose, "cannot create " + where);
  failure.check(H5Dwrite(dataset.get(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data),
                "cannot write " + where);
  return dataset;
}

void check_image(const ImageValue& image, const Failure& failure) {
  const std::size_t cells = image.x.size() * image.y.size();
  if (image.block.empty() || image.block == "." || image.block.find('/') != std::string::npos) {
    failure.fail("invalid image block name '" + image.block + "'");
  }
  if (image.x.empty() || image.y.empty() || image.image.size() != cells ||
      image.count.size() != cells) {
    failure.fail("image of block '" + image.block + "' has " + std::to_string(image.x.size()) +
                 " × " + std::to_string(image.y.size()) + " centres but " +
                 std::to_string(image.image.size()) + " values and " +
                 std::to_string(image.count.size()) + " counts");
  }
}

}  // namespace

void write_images(hid_t file, const std::vector<ImageValue>& images, const Failure& failure) {
  if (images.empty()) return;
  std::set<std::string> seen;
  for (const auto& image : images) {
    check_image(image, failure);
    if (!seen.insert(image.block).second) {
      failure.fail("image of block '" + image.block + "' given twice");
    }
  }
  H5Id gcpl = failure.untimed_plist(H5P_GROUP_CREATE);
  H5Id images_group = failure.own(H5Gcreate2(file, "images", H5P_DEFAULT, gcpl.get(), H5P_DEFAULT),
                                  H5Gclose, "cannot create group /images");
  for (const auto& image : images) {
    const std::string where = "/images/" + image.block;
    H5Id group = failure.own(
        H5Gcreate2(images_group.get(), image.block.c_str(), H5P_DEFAULT, gcpl.get(), H5P_DEFAULT),
        H5Gclose, "cannot create group " + where);
    if (!image.plot.empty()) failure.attribute(group.get(), where, "plot", image.plot);

    const hsize_t nx[1] = {image.x.size()};
    const hsize_t ny[1] = {image.y.size()};
    const hsize_t cells[2] = {image.y.size(), image.x.size()};
    H5Id x = write_dataset(group.get(), "x", where + "/x", 1, nx, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
                           image.x.data(), failure);
    H5Id y = write_dataset(group.get(), "y", where + "/y", 1, ny, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
                           image.y.data(), failure);
    make_coordinate(failure, x.get(), where + "/x", "x");
    make_coordinate(failure, y.get(), where + "/y", "y");
    write_cf_attributes(failure, x.get(), where + "/x", image.x_unit, image.block + " x");
    write_cf_attributes(failure, y.get(), where + "/y", image.y_unit, image.block + " y");

    H5Id values = write_dataset(group.get(), "image", where + "/image", 2, cells, H5T_IEEE_F64LE,
                                H5T_NATIVE_DOUBLE, image.image.data(), failure);
    write_cf_attributes(failure, values.get(), where + "/image", image.unit,
                        image.block + " image");
    H5Id count = write_dataset(group.get(), "count", where + "/count", 2, cells, H5T_STD_I64LE,
                               H5T_NATIVE_INT64, image.count.data(), failure);
    for (const auto& [dataset, name] :
         {std::pair{values.get(), "/image"}, {count.get(), "/count"}}) {
      const std::string at = where + name;
      attach_dimension(failure, dataset, at, y.get(), 0, "y");
      attach_dimension(failure, dataset, at, x.get(), 1, "x");
    }
    for (H5Id* id : {&values, &count, &x, &y})
      failure.check(id->reset(), "cannot close a dataset of " + where);
    failure.check(group.reset(), "cannot close " + where);
  }
  failure.check(images_group.reset(), "cannot close /images");
}

}  // namespace piezosim::hdf5
