// ground/onnx/protobuf.hpp - the protocol-buffer wire format, by hand, for the ONNX files
// of ground/onnx/: a writer and a bounds-checked reader of varints, 32/64-bit fixed
// values and length-delimited fields (no library, no generated code).
//
// Wire format: every field is a key varint (field number << 3 | wire type) and a value:
// wire type 0 a varint, 1 eight little-endian bytes, 2 a varint length and that many
// bytes (strings, bytes, nested messages, packed repeated scalars), 5 four little-endian
// bytes. Groups (wire types 3, 4) are refused: ONNX does not use them.
//
// The reader never reads past its bytes: a varint or a length that runs past the end
// throws InputError naming the source, the message path ("graph.node[3].attribute[1]")
// and the byte offset in the file.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace pinpoint::onnx {

enum WireType : int { kVarint = 0, kFixed64 = 1, kLengthDelimited = 2, kFixed32 = 5 };

class ProtoWriter {
 public:
  void varint(std::uint64_t v);
  void int_field(int field, std::int64_t v);  // wire type 0 (negative: 10 bytes, two's complement)
  void float_field(int field, float v);       // wire type 5
  void bytes_field(int field, std::string_view b);
  void message_field(int field, const ProtoWriter& m) { bytes_field(field, m.bytes()); }
  void packed_int64s(int field, const std::vector<std::int64_t>& v);
  const std::string& bytes() const { return out_; }

 private:
  void key(int field, int wire) { varint(static_cast<std::uint64_t>(field) << 3 | static_cast<std::uint64_t>(wire)); }
  std::string out_;
};

// One field as read: `value` holds a varint's or a fixed value's bits; `bytes` a
// length-delimited payload; `offset` where the payload starts in the file.
struct ProtoField {
  int number = 0;
  int wire = 0;
  std::uint64_t value = 0;
  std::string_view bytes;
  std::size_t offset = 0;
};

class ProtoReader {
 public:
  // data: one message's bytes, starting at byte `base` of the file `source`; where: its
  // path in the model, for the messages.
  ProtoReader(std::string_view data, std::size_t base, const std::string& source, std::string where);
  // The next field, false at the end; throws InputError on a truncated or malformed field.
  bool next(ProtoField& f);
  // A reader of a nested message (a length-delimited field), path `where`.
  ProtoReader nested(const ProtoField& f, const std::string& where) const;
  // The values of a repeated scalar field, packed or not (appended to out).
  void int64s(const ProtoField& f, std::vector<std::int64_t>& out) const;
  void floats(const ProtoField& f, std::vector<float>& out) const;
  // f's payload as a string; throws when the field is not length-delimited.
  std::string text(const ProtoField& f) const;
  std::int64_t integer(const ProtoField& f) const;  // a varint field (two's complement)
  float real(const ProtoField& f) const;            // a fixed32 field
  [[noreturn]] void fail(const std::string& what, std::size_t offset) const;
  const std::string& where() const { return where_; }

 private:
  std::uint64_t read_varint(std::size_t& pos) const;
  std::string_view data_;
  std::size_t base_;
  const std::string* source_;
  std::string where_;
  std::size_t pos_ = 0;
};

// A float's bits, little-endian, whatever the host's byte order.
void append_float_le(std::string& out, float v);
float float_le(const char* p);
std::int64_t int64_le(const char* p);

}  // namespace pinpoint::onnx
