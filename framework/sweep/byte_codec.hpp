// Internal to piezosim: values as bytes (doubles bit for bit), for what MPI ranks pass each
// other through SweepComm::gather (the sweep's run records, record_bytes.hpp; the tune's
// evaluations, framework/tune/tune_ranks.hpp). Both ends are the same build, so the bytes are
// the host's; the reader still refuses a blob that ends early.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>

#include "framework/error.hpp"

namespace piezosim {

struct ByteWriter {
  std::string out;
  template <typename T>
  void raw(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    out.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void str(const std::string& s) {
    raw(static_cast<std::uint64_t>(s.size()));
    out += s;
  }
};

struct ByteReader {
  const std::string& in;
  const char* what;  ///< what the bytes are, for the error ("sweep: run records")
  std::size_t pos = 0;
  template <typename T>
  T raw() {
    static_assert(std::is_trivially_copyable_v<T>);
    if (sizeof(T) > in.size() - pos) throw Error(std::string(what) + " end early");
    T v;
    std::memcpy(&v, in.data() + pos, sizeof v);
    pos += sizeof v;
    return v;
  }
  std::string str() {
    const auto n = raw<std::uint64_t>();
    if (n > in.size() - pos) throw Error(std::string(what) + " end early");
    std::string s = in.substr(pos, static_cast<std::size_t>(n));
    pos += static_cast<std::size_t>(n);
    return s;
  }
  /// A count of items of at least `item_bytes` bytes each, refused when the blob cannot hold
  /// that many (so that a corrupt count never becomes a huge allocation).
  std::size_t count(std::size_t item_bytes) {
    const auto n = raw<std::uint64_t>();
    if (item_bytes > 0 && n > (in.size() - pos) / item_bytes) {
      throw Error(std::string(what) + " end early");
    }
    return static_cast<std::size_t>(n);
  }
  bool done() const { return pos == in.size(); }
};

}  // namespace piezosim
