// common/wire_bytes.hpp - values by their bits between the processes of one run (the
// episode records of an eval split, a minibatch's shard gradients): native byte order and
// layout, since every rank runs the same build on the same kind of machine. The reader
// checks every length and throws std::runtime_error with the caller's message when the
// bytes run out. (Files, which outlive the build, use the explicit little-endian format of
// ground/train/serial.hpp instead.)
#pragma once
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

namespace pinpoint {

struct WireWriter {
  std::string& b;
  void bytes(const void* p, std::size_t n) { b.append(static_cast<const char*>(p), n); }
  template <class T>
  void pod(const T& v) {
    static_assert(std::is_trivially_copyable<T>::value, "bits only");
    bytes(&v, sizeof v);
  }
  void str(const std::string& s) {
    pod(static_cast<std::uint64_t>(s.size()));
    b.append(s);
  }
};

class WireReader {
 public:
  WireReader(const std::string& b, std::string truncated_message) : b_(b), truncated_(std::move(truncated_message)) {}
  void bytes(void* dst, std::size_t n) {
    need(n);
    std::memcpy(dst, b_.data() + pos_, n);
    pos_ += n;
  }
  template <class T>
  void pod(T& v) {
    static_assert(std::is_trivially_copyable<T>::value, "bits only");
    bytes(&v, sizeof v);
  }
  void str(std::string& s) {
    std::uint64_t n = 0;
    pod(n);
    need(n);
    s.assign(b_, pos_, n);
    pos_ += n;
  }
  bool at_end() const { return pos_ == b_.size(); }

 private:
  void need(std::size_t n) const {
    if (n > b_.size() - pos_) throw std::runtime_error(truncated_);
  }
  const std::string& b_;
  std::string truncated_;
  std::size_t pos_ = 0;
};

}  // namespace pinpoint
