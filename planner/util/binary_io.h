// Little helpers for the project's binary formats (datasets, models): a growing write
// buffer with a trailing FNV-1a checksum, and a bounds-checked reader that never reads past
// the end. Format errors throw BinaryFormatError with one line naming the file.
#pragma once
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "hashing.h"

namespace lw {

struct BinaryFormatError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::string readWholeFile(const std::string& path);

class BinaryWriter {
 public:
  void bytes(const void* p, std::size_t n) {
    const char* c = static_cast<const char*>(p);
    buffer_.insert(buffer_.end(), c, c + n);
  }
  void u32(std::uint32_t v) { bytes(&v, 4); }
  void u64(std::uint64_t v) { bytes(&v, 8); }
  void f64(double v) { bytes(&v, 8); }
  void doubles(const double* p, std::size_t n) { bytes(p, n * 8); }
  void floats(const float* p, std::size_t n) { bytes(p, n * 4); }
  void str(const std::string& s) {
    u32(std::uint32_t(s.size()));
    bytes(s.data(), s.size());
  }
  void finishWithChecksum() { u64(fnv1a64(buffer_.data(), buffer_.size())); }
  const std::vector<char>& buffer() const { return buffer_; }

 private:
  std::vector<char> buffer_;
};

class BinaryReader {
 public:
  BinaryReader(const std::string& data, std::string origin) : data_(data), origin_(std::move(origin)) {}
  // Checks the trailing checksum and excludes it from what remains to be read.
  void verifyChecksum() {
    if (data_.size() < 8) throw BinaryFormatError("'" + origin_ + "' is truncated (too short)");
    std::uint64_t stored;
    std::memcpy(&stored, data_.data() + data_.size() - 8, 8);
    end_ = data_.size() - 8;
#ifndef LATENTWALK_FUZZING  // fuzzers skip the checksum so that mutations reach the parser
    if (fnv1a64(data_.data(), end_) != stored)
      throw BinaryFormatError("'" + origin_ + "' is corrupt or truncated (checksum mismatch)");
#endif
  }
  void bytes(void* p, std::size_t n) {
    if (n > remaining()) throw BinaryFormatError("'" + origin_ + "' is truncated");
    std::memcpy(p, data_.data() + pos_, n);
    pos_ += n;
  }
  std::uint32_t u32() { std::uint32_t v; bytes(&v, 4); return v; }
  std::uint64_t u64() { std::uint64_t v; bytes(&v, 8); return v; }
  double f64() { double v; bytes(&v, 8); return v; }
  void doubles(double* p, std::size_t n) {
    if (n > remaining() / 8) throw BinaryFormatError("'" + origin_ + "' is truncated");
    bytes(p, n * 8);
  }
  void floats(float* p, std::size_t n) {
    if (n > remaining() / 4) throw BinaryFormatError("'" + origin_ + "' is truncated");
    bytes(p, n * 4);
  }
  std::string str() {
    const std::uint32_t n = u32();
    if (n > (1u << 20) || n > remaining()) throw BinaryFormatError("'" + origin_ + "' is corrupt (bad string length)");
    std::string s(n, '\0');
    bytes(s.data(), n);
    return s;
  }
  std::size_t remaining() const { return (end_ == std::string::npos ? data_.size() : end_) - pos_; }

 private:
  const std::string& data_;
  std::string origin_;
  std::size_t pos_ = 0;
  std::size_t end_ = std::string::npos;
};

}  // namespace lw
