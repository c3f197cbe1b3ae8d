#pragma once
// Files: atomic writes (temp file, fsync, rename), checksums, and a small binary reader/writer
// used by policy and checkpoint formats.
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "mdp/error.hpp"

namespace mdp {

/// Writes `bytes` to `file` so that readers see either the old or the new content, never a part.
void write_atomic(const std::filesystem::path& file, std::string_view bytes);
std::string read_file(const std::filesystem::path& file);
/// CRC-32 (IEEE) of the bytes.
std::uint32_t crc32(std::string_view bytes);
/// FNV-1a 64-bit.
std::uint64_t fnv1a(std::string_view bytes, std::uint64_t h = 0xcbf29ce484222325ULL);

class BinaryWriter {
 public:
  template <class T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto* p = reinterpret_cast<const char*>(&v);
    buf_.append(p, sizeof(T));
  }
  void put_string(std::string_view s) {
    put<std::uint64_t>(s.size());
    buf_.append(s);
  }
  template <class T>
  void put_array(std::span<const T> v) {
    put<std::uint64_t>(v.size());
    buf_.append(reinterpret_cast<const char*>(v.data()), v.size_bytes());
  }
  const std::string& bytes() const { return buf_; }
  std::string& bytes() { return buf_; }

 private:
  std::string buf_;
};

/// Bounds-checked reader; every failure is an Error naming the file and what was being read.
class BinaryReader {
 public:
  BinaryReader(std::string_view bytes, std::string file) : data_(bytes), file_(std::move(file)) {}
  template <class T>
  T get(const char* what) {
    static_assert(std::is_trivially_copyable_v<T>);
    need(sizeof(T), what);
    T v;
    std::memcpy(&v, data_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  std::string get_string(const char* what, std::size_t max_len = 1 << 20) {
    auto n = get<std::uint64_t>(what);
    if (n > max_len) fail(what, "length out of range");
    need(n, what);
    std::string s(data_.substr(pos_, n));
    pos_ += n;
    return s;
  }
  template <class T>
  std::vector<T> get_array(const char* what, std::size_t max_count) {
    auto n = get<std::uint64_t>(what);
    if (n > max_count) fail(what, "count out of range");
    need(n * sizeof(T), what);
    std::vector<T> v(n);
    std::memcpy(v.data(), data_.data() + pos_, n * sizeof(T));
    pos_ += n * sizeof(T);
    return v;
  }
  std::size_t position() const { return pos_; }
  std::size_t remaining() const { return data_.size() - pos_; }
  [[noreturn]] void fail(const char* what, const std::string& why) const {
    throw Error(file_ + ": corrupt or incompatible file (" + what + ": " + why + ")");
  }

 private:
  void need(std::size_t n, const char* what) const {
    if (n > data_.size() - pos_) fail(what, "file is truncated");
  }
  std::string_view data_;
  std::size_t pos_ = 0;
  std::string file_;
};

}  // namespace mdp
