// ground/train/serial.hpp - little binary writer/reader of the checkpoint file: fixed-width
// little-endian integers, IEEE doubles/floats by their bits, length-prefixed strings and
// arrays. The reader throws InputError naming the file on truncation.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "common/error.hpp"

namespace pinpoint::train {

class ByteWriter {
 public:
  void u64(std::uint64_t v) {
    for (int i = 0; i < 8; ++i) buf_.push_back(static_cast<char>((v >> (8 * i)) & 0xFFu));
  }
  void i64(std::int64_t v) { u64(static_cast<std::uint64_t>(v)); }
  void f64(double v) {
    std::uint64_t u = 0;
    std::memcpy(&u, &v, sizeof u);
    u64(u);
  }
  void f32s(const float* p, std::size_t n) {
    u64(n);
    for (std::size_t i = 0; i < n; ++i) {
      std::uint32_t u = 0;
      std::memcpy(&u, p + i, sizeof u);
      for (int b = 0; b < 4; ++b) buf_.push_back(static_cast<char>((u >> (8 * b)) & 0xFFu));
    }
  }
  void f64s(const double* p, std::size_t n) {
    u64(n);
    for (std::size_t i = 0; i < n; ++i) f64(p[i]);
  }
  void str(const std::string& s) {
    u64(s.size());
    buf_.append(s);
  }
  const std::string& bytes() const { return buf_; }

 private:
  std::string buf_;
};

class ByteReader {
 public:
  ByteReader(const std::string& bytes, std::string source) : b_(bytes), src_(std::move(source)) {}
  std::uint64_t u64() {
    need(8);
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(static_cast<unsigned char>(b_[pos_ + i])) << (8 * i);
    pos_ += 8;
    return v;
  }
  std::int64_t i64() { return static_cast<std::int64_t>(u64()); }
  double f64() {
    const std::uint64_t u = u64();
    double v = 0.0;
    std::memcpy(&v, &u, sizeof v);
    return v;
  }
  std::vector<float> f32s() {
    const std::uint64_t n = u64();
    need_items(n, 4);
    std::vector<float> out(n);
    for (std::uint64_t i = 0; i < n; ++i) {
      std::uint32_t u = 0;
      for (int b = 0; b < 4; ++b)
        u |= static_cast<std::uint32_t>(static_cast<unsigned char>(b_[pos_ + 4 * i + b])) << (8 * b);
      std::memcpy(&out[i], &u, sizeof u);
    }
    pos_ += n * 4;
    return out;
  }
  std::vector<double> f64s() {
    const std::uint64_t n = u64();
    need_items(n, 8);
    std::vector<double> out(n);
    for (auto& v : out) v = f64();
    return out;
  }
  std::string str() {
    const std::uint64_t n = u64();
    need_items(n, 1);
    std::string s = b_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  bool at_end() const { return pos_ == b_.size(); }

 private:
  void need(std::uint64_t n) const {
    if (n > b_.size() - pos_) throw InputError(src_ + ": checkpoint truncated at byte " + std::to_string(pos_));
  }
  // `n` elements of `size` bytes each, checked without overflowing n * size (a corrupt
  // count near 2^64 would wrap to a small byte count).
  void need_items(std::uint64_t n, std::uint64_t size) const {
    const std::uint64_t left = b_.size() - pos_;
    if (n > left / size) {
      throw InputError(src_ + ": checkpoint truncated at byte " + std::to_string(pos_) + " (or corrupt): a count of " +
                       std::to_string(n) + " elements of " + std::to_string(size) + " bytes, but only " +
                       std::to_string(left) + " bytes follow");
    }
  }
  const std::string& b_;
  std::string src_;
  std::size_t pos_ = 0;
};

}  // namespace pinpoint::train
