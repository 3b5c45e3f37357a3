#pragma once
// The whole state of a World as bytes, to stop a run and continue it later with the same bits:
// every particle, contact (shared columns, every model's table and property sets), wall, wall
// contact, the neighbour lists and their reference positions (a continued run rebuilds exactly
// when the uninterrupted one would), the break events, the step counter and the clock. The
// format is this build's memory layout (the same machine and build, not an exchange format);
// its header names the format version and the layout checks, so a foreign file is refused.
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

#include "dem/engine/world.hpp"

namespace gbmlab::dem {

class BinaryWriter {
public:
  template <typename T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto* p = reinterpret_cast<const char*>(&v);
    bytes_.append(p, sizeof(T));
  }
  template <typename T>
  void put(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    put<std::uint64_t>(v.size());
    bytes_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  void put(const std::string& s) {
    put<std::uint64_t>(s.size());
    bytes_.append(s);
  }
  template <typename T>
  void operator()(const T& v) { put(v); }  // one walk of the fields serves writer and reader
  const std::string& bytes() const { return bytes_; }

private:
  std::string bytes_;
};

// Reads what BinaryWriter wrote; InputError naming `source` when the bytes run out.
class BinaryReader {
public:
  BinaryReader(std::string bytes, std::string source) : bytes_(std::move(bytes)), source_(std::move(source)) {}
  template <typename T>
  void get(T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    need(sizeof(T));
    std::memcpy(&v, bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
  }
  template <typename T>
  void get(std::vector<T>& v) {
    std::uint64_t n = 0;
    get(n);
    need(n * sizeof(T));
    v.resize(n);
    if (n) std::memcpy(v.data(), bytes_.data() + pos_, n * sizeof(T));  // an empty vector's data() may be null
    pos_ += n * sizeof(T);
  }
  void get(std::string& s) {
    std::uint64_t n = 0;
    get(n);
    need(n);
    s = bytes_.substr(pos_, n);
    pos_ += n;
  }
  template <typename T>
  void operator()(T& v) { get(v); }
  bool at_end() const { return pos_ == bytes_.size(); }
  const std::string& source() const { return source_; }

private:
  void need(std::uint64_t n) const;
  std::string bytes_, source_;
  std::size_t pos_ = 0;
};

void write_world(BinaryWriter& out, const World& w);
void read_world(BinaryReader& in, World& w);

}  // namespace gbmlab::dem
