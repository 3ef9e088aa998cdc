// Reading HDF5 files; see hdf5_reader.hpp. The reading itself is hdf5_direct_access.cpp's,
// here or in the helper process (hdf5_helper_access.cpp).
#include "output/hdf5_reader.hpp"

#include <atomic>

#include "framework/error.hpp"
#include "output/hdf5_file_access.hpp"

namespace piezosim {

namespace {
std::atomic<Hdf5Isolation> g_default_isolation{Hdf5Isolation::helper};
}  // namespace

Hdf5Isolation default_hdf5_isolation() { return g_default_isolation.load(); }

void set_default_hdf5_isolation(Hdf5Isolation isolation) { g_default_isolation.store(isolation); }

std::vector<double> Hdf5Matrix::column(std::size_t c) const {
  if (c >= cols) {
    throw Error("column " + std::to_string(c) + " requested of a dataset with " +
                std::to_string(cols) + " column(s)");
  }
  std::vector<double> v(rows);
  for (std::size_t r = 0; r < rows; ++r) v[r] = data[r * cols + c];
  return v;
}

Hdf5Reader::Hdf5Reader(const std::string& path, Hdf5Isolation isolation)
    : path_(path),
      access_(isolation == Hdf5Isolation::helper ? hdf5::open_in_helper(path)
                                                 : hdf5::open_direct(path)) {}

Hdf5Reader::~Hdf5Reader() = default;
Hdf5Reader::Hdf5Reader(Hdf5Reader&&) noexcept = default;
Hdf5Reader& Hdf5Reader::operator=(Hdf5Reader&&) noexcept = default;

bool Hdf5Reader::has_dataset(const std::string& dataset) const {
  return access().has_dataset(dataset);
}

std::vector<std::string> Hdf5Reader::datasets(const std::string& group) const {
  return access().datasets(group);
}

Hdf5Matrix Hdf5Reader::read(const std::string& dataset, std::size_t max_values) const {
  return access().read(dataset, max_values);
}

std::string Hdf5Reader::dimension_scale(const std::string& dataset, unsigned dim) const {
  return access().dimension_scale(dataset, dim);
}

std::string Hdf5Reader::string_attribute(const std::string& object, const std::string& name) const {
  return access().string_attribute(object, name);
}

void Hdf5Reader::close() {
  if (!access_) return;
  const std::unique_ptr<hdf5::FileAccess> closing = std::move(access_);
  closing->close();
}

hdf5::FileAccess& Hdf5Reader::access() const {
  if (!access_) throw Error("HDF5 file '" + path_ + "': read after close()");
  return *access_;
}

}  // namespace piezosim
