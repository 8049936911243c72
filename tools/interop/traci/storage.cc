#include "tools/interop/traci/storage.h"

#include <libsumo/TraCIConstants.h>

#include <bit>
#include <cstring>

namespace utm::traci {
namespace {

void PutBigEndian32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  out.push_back(static_cast<std::uint8_t>(v >> 24));
  out.push_back(static_cast<std::uint8_t>(v >> 16));
  out.push_back(static_cast<std::uint8_t>(v >> 8));
  out.push_back(static_cast<std::uint8_t>(v));
}

}  // namespace

void Writer::Int(std::int32_t value) { PutBigEndian32(bytes_, static_cast<std::uint32_t>(value)); }

void Writer::Double(double value) {
  const auto bits = std::bit_cast<std::uint64_t>(value);
  for (int shift = 56; shift >= 0; shift -= 8) {
    bytes_.push_back(static_cast<std::uint8_t>(bits >> shift));
  }
}

void Writer::String(std::string_view value) {
  Int(static_cast<std::int32_t>(value.size()));
  bytes_.insert(bytes_.end(), value.begin(), value.end());
}

void Writer::StringList(const std::vector<std::string>& values) {
  Int(static_cast<std::int32_t>(values.size()));
  for (const std::string& s : values) String(s);
}

void Writer::TypedInt(std::int32_t value) {
  UByte(libsumo::TYPE_INTEGER);
  Int(value);
}

void Writer::TypedDouble(double value) {
  UByte(libsumo::TYPE_DOUBLE);
  Double(value);
}

void Writer::TypedString(std::string_view value) {
  UByte(libsumo::TYPE_STRING);
  String(value);
}

void Writer::TypedStringList(const std::vector<std::string>& values) {
  UByte(libsumo::TYPE_STRINGLIST);
  StringList(values);
}

void Writer::Position2D(double x, double y) {
  UByte(libsumo::POSITION_2D);
  Double(x);
  Double(y);
}

void Writer::Position3D(double x, double y, double z) {
  UByte(libsumo::POSITION_3D);
  Double(x);
  Double(y);
  Double(z);
}

void Writer::PatchInt(std::size_t at, std::int32_t value) {
  const auto v = static_cast<std::uint32_t>(value);
  bytes_.at(at) = static_cast<std::uint8_t>(v >> 24);
  bytes_.at(at + 1) = static_cast<std::uint8_t>(v >> 16);
  bytes_.at(at + 2) = static_cast<std::uint8_t>(v >> 8);
  bytes_.at(at + 3) = static_cast<std::uint8_t>(v);
}

bool Reader::WithinLimit(std::size_t size, std::size_t limit, const char* what, const char* unit) {
  if (size <= limit) return true;
  limit_error_ = std::string("a ") + what + " of " + std::to_string(size) + " " + unit +
                 " is over the server's limit of " + std::to_string(limit) + " " + unit;
  Fail();
  return false;
}

bool Reader::Need(std::size_t n) {
  if (!ok_ || remaining() < n) {
    Fail();
    return false;
  }
  return true;
}

int Reader::UByte() {
  if (!Need(1)) return 0;
  return data_[pos_++];
}

int Reader::Byte() {
  if (!Need(1)) return 0;
  return static_cast<std::int8_t>(data_[pos_++]);
}

std::int32_t Reader::Int() {
  if (!Need(4)) return 0;
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v = (v << 8) | data_[pos_++];
  return static_cast<std::int32_t>(v);
}

double Reader::Double() {
  if (!Need(8)) return 0.0;
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v = (v << 8) | data_[pos_++];
  return std::bit_cast<double>(v);
}

std::string Reader::String() {
  const std::int32_t length = Int();
  if (!ok_ || length < 0 ||
      !WithinLimit(static_cast<std::size_t>(length), limits_.max_string_bytes, "string", "bytes") ||
      !Need(static_cast<std::size_t>(length))) {
    Fail();
    return {};
  }
  std::string s(reinterpret_cast<const char*>(data_.data() + pos_),
                static_cast<std::size_t>(length));
  pos_ += static_cast<std::size_t>(length);
  return s;
}

std::vector<std::string> Reader::StringList() {
  const std::int32_t count = Int();
  // Every string needs at least its 4-byte length, which bounds a sane count.
  if (!ok_ || count < 0 ||
      !WithinLimit(static_cast<std::size_t>(count), limits_.max_list_items, "list", "items") ||
      static_cast<std::size_t>(count) > remaining() / 4) {
    Fail();
    return {};
  }
  std::vector<std::string> out;
  out.reserve(static_cast<std::size_t>(count));
  for (std::int32_t i = 0; i < count && ok_; ++i) out.push_back(String());
  if (!ok_) return {};
  return out;
}

bool Reader::ExpectType(int type) {
  if (UByte() != type) {
    Fail();
    return false;
  }
  return true;
}

std::int32_t Reader::TypedInt() { return ExpectType(libsumo::TYPE_INTEGER) ? Int() : 0; }
double Reader::TypedDouble() { return ExpectType(libsumo::TYPE_DOUBLE) ? Double() : 0.0; }
std::string Reader::TypedString() { return ExpectType(libsumo::TYPE_STRING) ? String() : ""; }
int Reader::TypedByte() { return ExpectType(libsumo::TYPE_BYTE) ? Byte() : 0; }
int Reader::TypedUByte() { return ExpectType(libsumo::TYPE_UBYTE) ? UByte() : 0; }

std::int32_t Reader::Compound() {
  if (!ExpectType(libsumo::TYPE_COMPOUND)) return 0;
  const std::int32_t n = Int();
  if (n < 0 ||
      !WithinLimit(static_cast<std::size_t>(n), limits_.max_list_items, "compound", "items")) {
    Fail();
    return 0;
  }
  return n;
}

void Reader::Skip(std::size_t n) {
  if (Need(n)) pos_ += n;
}

}  // namespace utm::traci
