// Big-endian encoder and bounds-checked decoder for the TraCI wire format (SUMO's
// tcpip::Storage layout): ubyte, byte, int32, double, length-prefixed latin-1 strings,
// string lists, and the typed values that TraCI variables carry.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace utm::traci {

/// Append-only big-endian byte buffer.
class Writer {
 public:
  /// Appends one unsigned byte (value in [0, 255]; higher bits are dropped).
  void UByte(int value) { bytes_.push_back(static_cast<std::uint8_t>(value)); }
  /// Appends one signed byte (value in [-128, 127]).
  void Byte(int value) { UByte(static_cast<std::uint8_t>(static_cast<std::int8_t>(value))); }
  /// Appends a 32-bit signed integer, big-endian.
  void Int(std::int32_t value);
  /// Appends an IEEE-754 double, big-endian.
  void Double(double value);
  /// Appends int32 length + raw bytes (TraCI strings are latin-1; bytes are copied as is).
  void String(std::string_view value);
  /// Appends int32 count + each string as in String().
  void StringList(const std::vector<std::string>& values);
  /// Appends raw bytes without a length prefix.
  void Raw(std::span<const std::uint8_t> data) {
    bytes_.insert(bytes_.end(), data.begin(), data.end());
  }

  /// Typed values: a type byte (libsumo TYPE_* / POSITION_*) followed by the value.
  void TypedInt(std::int32_t value);
  void TypedDouble(double value);
  void TypedString(std::string_view value);
  void TypedStringList(const std::vector<std::string>& values);
  void Position2D(double x, double y);
  void Position3D(double x, double y, double z);

  /// Overwrites the int32 at byte offset `at` (must be < size() - 3).
  void PatchInt(std::size_t at, std::int32_t value);

  std::size_t size() const { return bytes_.size(); }
  const std::vector<std::uint8_t>& bytes() const { return bytes_; }
  std::vector<std::uint8_t>& mutable_bytes() { return bytes_; }
  void clear() { bytes_.clear(); }

 private:
  std::vector<std::uint8_t> bytes_;
};

/// Size limits a Reader enforces on what it decodes (a client's request); the defaults accept
/// anything that fits the data.
struct ReadLimits {
  /// Longest string [bytes] String() and TypedString() accept.
  std::size_t max_string_bytes = std::numeric_limits<std::size_t>::max();
  /// Most items StringList() and Compound() accept.
  std::size_t max_list_items = std::numeric_limits<std::size_t>::max();
};

/// Reads big-endian values from a byte span without ever reading past its end. A read that
/// would overrun, or a string or list over its ReadLimits, marks the reader failed (ok() ==
/// false), returns a zero value and leaves the position at the end; all later reads also fail.
/// No exceptions are thrown.
class Reader {
 public:
  explicit Reader(std::span<const std::uint8_t> data, ReadLimits limits = {})
      : data_(data), limits_(limits) {}

  int UByte();
  int Byte();
  std::int32_t Int();
  double Double();
  /// Reads int32 length + bytes. A negative length, one longer than the remaining data or one
  /// over ReadLimits::max_string_bytes fails.
  std::string String();
  /// Reads int32 count + strings; a negative count, one that cannot fit or one over
  /// ReadLimits::max_list_items fails.
  std::vector<std::string> StringList();

  /// Typed reads: the next byte must be the expected TraCI type id, else the reader fails.
  std::int32_t TypedInt();
  double TypedDouble();
  std::string TypedString();
  int TypedByte();
  int TypedUByte();
  /// Reads TYPE_COMPOUND + int32 item count; returns the count (in [0, max_list_items]) or
  /// fails.
  std::int32_t Compound();

  /// Skips n bytes (fails when fewer remain).
  void Skip(std::size_t n);
  /// Marks the reader failed (used by callers that detect semantic errors).
  void Fail() {
    ok_ = false;
    pos_ = data_.size();
  }

  bool ok() const { return ok_; }
  std::size_t position() const { return pos_; }
  std::size_t remaining() const { return data_.size() - pos_; }
  bool at_end() const { return pos_ == data_.size(); }
  /// When the reader failed on a ReadLimits bound: what was too large and the limit (e.g.
  /// "a string of 5000 bytes is over the server's limit of 4096 bytes"); else empty.
  const std::string& limit_error() const { return limit_error_; }

 private:
  bool Need(std::size_t n);
  bool ExpectType(int type);
  /// Fails with limit_error() when `size` (of `what`, in `unit`) is over `limit`.
  bool WithinLimit(std::size_t size, std::size_t limit, const char* what, const char* unit);

  std::span<const std::uint8_t> data_;
  ReadLimits limits_;
  std::size_t pos_ = 0;
  bool ok_ = true;
  std::string limit_error_;
};

}  // namespace utm::traci
