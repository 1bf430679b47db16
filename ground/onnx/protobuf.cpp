#include "ground/onnx/protobuf.hpp"

#include <cstring>

#include "common/error.hpp"

namespace pinpoint::onnx {

void ProtoWriter::varint(std::uint64_t v) {
  while (v >= 0x80) {
    out_.push_back(static_cast<char>((v & 0x7f) | 0x80));
    v >>= 7;
  }
  out_.push_back(static_cast<char>(v));
}

void ProtoWriter::int_field(int field, std::int64_t v) {
  key(field, kVarint);
  varint(static_cast<std::uint64_t>(v));
}

void ProtoWriter::float_field(int field, float v) {
  key(field, kFixed32);
  append_float_le(out_, v);
}

void ProtoWriter::bytes_field(int field, std::string_view b) {
  key(field, kLengthDelimited);
  varint(b.size());
  out_.append(b.data(), b.size());
}

void ProtoWriter::packed_int64s(int field, const std::vector<std::int64_t>& v) {
  ProtoWriter p;
  for (const std::int64_t x : v) p.varint(static_cast<std::uint64_t>(x));
  bytes_field(field, p.bytes());
}

void append_float_le(std::string& out, float v) {
  std::uint32_t u = 0;
  static_assert(sizeof u == sizeof v, "float32");
  std::memcpy(&u, &v, sizeof u);
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((u >> (8 * i)) & 0xff));
}

float float_le(const char* p) {
  std::uint32_t u = 0;
  for (int i = 0; i < 4; ++i) u |= static_cast<std::uint32_t>(static_cast<unsigned char>(p[i])) << (8 * i);
  float v = 0.0f;
  std::memcpy(&v, &u, sizeof v);
  return v;
}

std::int64_t int64_le(const char* p) {
  std::uint64_t u = 0;
  for (int i = 0; i < 8; ++i) u |= static_cast<std::uint64_t>(static_cast<unsigned char>(p[i])) << (8 * i);
  return static_cast<std::int64_t>(u);
}

ProtoReader::ProtoReader(std::string_view data, std::size_t base, const std::string& source, std::string where)
    : data_(data), base_(base), source_(&source), where_(std::move(where)) {}

void ProtoReader::fail(const std::string& what, std::size_t offset) const {
  throw InputError(*source_ + ": ONNX " + (where_.empty() ? std::string("model") : where_) + ": " + what + " (byte " +
                   std::to_string(offset) + ")");
}

std::uint64_t ProtoReader::read_varint(std::size_t& pos) const {
  std::uint64_t v = 0;
  for (int shift = 0; shift < 64; shift += 7) {
    if (pos >= data_.size()) fail("truncated: a varint runs past the end of the message", base_ + pos);
    const auto b = static_cast<unsigned char>(data_[pos++]);
    v |= static_cast<std::uint64_t>(b & 0x7f) << shift;
    if ((b & 0x80) == 0) return v;
  }
  fail("corrupt: a varint longer than 10 bytes", base_ + pos);
}

bool ProtoReader::next(ProtoField& f) {
  if (pos_ >= data_.size()) return false;
  const std::size_t start = pos_;
  const std::uint64_t key = read_varint(pos_);
  f.number = static_cast<int>(key >> 3);
  f.wire = static_cast<int>(key & 7);
  if (f.number <= 0 || (key >> 3) > 0x1fffffff)
    fail("corrupt: field number " + std::to_string(key >> 3), base_ + start);
  f.value = 0;
  f.bytes = {};
  f.offset = base_ + pos_;
  std::size_t size = 0;
  switch (f.wire) {
    case kVarint:
      f.value = read_varint(pos_);
      return true;
    case kFixed64:
      size = 8;
      break;
    case kFixed32:
      size = 4;
      break;
    case kLengthDelimited: {
      const std::uint64_t n = read_varint(pos_);
      f.offset = base_ + pos_;
      if (n > data_.size() - pos_) {
        fail("truncated: field " + std::to_string(f.number) + " declares " + std::to_string(n) + " bytes, " +
                 std::to_string(data_.size() - pos_) + " remain",
             base_ + start);
      }
      size = static_cast<std::size_t>(n);
      break;
    }
    default:
      fail("corrupt: field " + std::to_string(f.number) + " has wire type " + std::to_string(f.wire) +
               " (only 0, 1, 2 and 5 exist in ONNX)",
           base_ + start);
  }
  if (size > data_.size() - pos_)
    fail("truncated: field " + std::to_string(f.number) + " runs past the end", base_ + start);
  f.bytes = data_.substr(pos_, size);
  if (f.wire == kFixed32 || f.wire == kFixed64) {
    for (std::size_t i = 0; i < size; ++i)
      f.value |= static_cast<std::uint64_t>(static_cast<unsigned char>(f.bytes[i])) << (8 * i);
  }
  pos_ += size;
  return true;
}

ProtoReader ProtoReader::nested(const ProtoField& f, const std::string& where) const {
  if (f.wire != kLengthDelimited) fail("field " + std::to_string(f.number) + " is not a message", f.offset);
  return ProtoReader(f.bytes, f.offset, *source_, where);
}

void ProtoReader::int64s(const ProtoField& f, std::vector<std::int64_t>& out) const {
  if (f.wire == kVarint) {
    out.push_back(static_cast<std::int64_t>(f.value));
    return;
  }
  ProtoReader p = nested(f, where_);
  std::size_t pos = 0;
  while (pos < p.data_.size()) out.push_back(static_cast<std::int64_t>(p.read_varint(pos)));
}

void ProtoReader::floats(const ProtoField& f, std::vector<float>& out) const {
  if (f.wire == kFixed32) {
    out.push_back(float_le(f.bytes.data()));
    return;
  }
  if (f.wire != kLengthDelimited || f.bytes.size() % 4 != 0) {
    fail("field " + std::to_string(f.number) + ": packed floats of " + std::to_string(f.bytes.size()) +
             " bytes (not a multiple of 4)",
         f.offset);
  }
  for (std::size_t i = 0; i < f.bytes.size(); i += 4) out.push_back(float_le(f.bytes.data() + i));
}

std::string ProtoReader::text(const ProtoField& f) const {
  if (f.wire != kLengthDelimited) fail("field " + std::to_string(f.number) + " is not a string", f.offset);
  return std::string(f.bytes);
}

std::int64_t ProtoReader::integer(const ProtoField& f) const {
  if (f.wire != kVarint) fail("field " + std::to_string(f.number) + " is not an integer", f.offset);
  return static_cast<std::int64_t>(f.value);
}

float ProtoReader::real(const ProtoField& f) const {
  if (f.wire != kFixed32) fail("field " + std::to_string(f.number) + " is not a float", f.offset);
  return float_le(f.bytes.data());
}

}  // namespace pinpoint::onnx
