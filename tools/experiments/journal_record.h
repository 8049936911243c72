// Binary records of a run journal (tools/experiments/sweep_journal.h, regress_journal.h): a
// fixed 8-byte magic, little-endian fields (8-byte integers and doubles, 4-byte floats, by
// their bit patterns, so a value read back is the value written, NaN included; strings as length
// and bytes, so any byte sequence survives) and a trailing 64-bit FNV-1a checksum of everything
// before it. A record is written whole with writeFileAtomically; the checksum catches a file
// damaged afterwards.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace utm::experiments {

/// Builds one record.
class RecordWriter {
 public:
  /// `magic`: exactly 8 bytes naming the record kind and its version (e.g. "UTMSWC01").
  explicit RecordWriter(std::string_view magic);
  void u64(std::uint64_t v);
  void i64(std::int64_t v);
  void f64(double v);
  void f32(float v);
  void str(std::string_view s);
  /// The record's bytes, checksum appended.
  std::string finish() const;

 private:
  std::string bytes_;
};

/// Reads one record back. Every read throws std::runtime_error naming the origin when the
/// record is shorter than the field.
class RecordReader {
 public:
  /// Reads `file` (at most 1 GiB). Throws std::runtime_error naming it when it cannot be
  /// read, is too large, has another magic or a wrong checksum.
  RecordReader(const std::filesystem::path& file, std::string_view magic);
  std::uint64_t u64();
  std::int64_t i64();
  double f64();
  float f32();
  std::string str();
  /// Throws unless every byte was read.
  void expectEnd() const;

 private:
  [[noreturn]] void fail(const std::string& what) const;
  std::string origin_;
  std::string bytes_;
  std::size_t pos_ = 0, end_ = 0;
};

}  // namespace utm::experiments
