#include "tools/experiments/journal_record.h"

#include <bit>
#include <fstream>
#include <iterator>
#include <span>
#include <stdexcept>
#include <system_error>

#include "tools/experiments/checksum.h"

namespace utm::experiments {
namespace {

constexpr std::size_t kMagicBytes = 8;
constexpr std::uintmax_t kMaxRecordBytes = std::uintmax_t{1} << 30;

void put(std::string& out, std::uint64_t v, int bytes = 8) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}

std::uint64_t get(const std::string& bytes, std::size_t pos, int n = 8) {
  std::uint64_t v = 0;
  for (int i = 0; i < n; ++i) {
    v |= std::uint64_t{static_cast<unsigned char>(bytes[pos + i])} << (8 * i);
  }
  return v;
}

std::uint64_t checksum(std::string_view bytes) {
  return fnv1a64(std::span(reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size()));
}

}  // namespace

RecordWriter::RecordWriter(std::string_view magic) : bytes_(magic) {
  if (magic.size() != kMagicBytes) throw std::logic_error("record magic must be 8 bytes");
}

void RecordWriter::u64(std::uint64_t v) { put(bytes_, v); }
void RecordWriter::i64(std::int64_t v) { put(bytes_, static_cast<std::uint64_t>(v)); }
void RecordWriter::f64(double v) { put(bytes_, std::bit_cast<std::uint64_t>(v)); }
void RecordWriter::f32(float v) { put(bytes_, std::bit_cast<std::uint32_t>(v), 4); }

void RecordWriter::str(std::string_view s) {
  put(bytes_, s.size());
  bytes_.append(s);
}

std::string RecordWriter::finish() const {
  std::string out = bytes_;
  put(out, checksum(bytes_));
  return out;
}

RecordReader::RecordReader(const std::filesystem::path& file, std::string_view magic)
    : origin_(file.string()) {
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(file, ec);
  if (ec) fail("cannot read: " + ec.message());
  if (size > kMaxRecordBytes) fail("larger than 1 GiB");
  std::ifstream in(file, std::ios::binary);
  bytes_.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  if (!in.eof() && in.fail()) fail("cannot read");
  if (bytes_.size() < kMagicBytes + 8 || bytes_.compare(0, kMagicBytes, magic) != 0) {
    fail("not a journal record of this kind (magic " + std::string(magic) + ")");
  }
  end_ = bytes_.size() - 8;
  if (get(bytes_, end_) != checksum(std::string_view(bytes_).substr(0, end_)))
    fail("checksum mismatch");
  pos_ = kMagicBytes;
}

std::uint64_t RecordReader::u64() {
  if (end_ - pos_ < 8) fail("truncated record");
  const std::uint64_t v = get(bytes_, pos_);
  pos_ += 8;
  return v;
}

std::int64_t RecordReader::i64() { return static_cast<std::int64_t>(u64()); }
double RecordReader::f64() { return std::bit_cast<double>(u64()); }

float RecordReader::f32() {
  if (end_ - pos_ < 4) fail("truncated record");
  const auto v = static_cast<std::uint32_t>(get(bytes_, pos_, 4));
  pos_ += 4;
  return std::bit_cast<float>(v);
}

std::string RecordReader::str() {
  const std::uint64_t n = u64();
  if (n > end_ - pos_) fail("truncated record");
  std::string s = bytes_.substr(pos_, n);
  pos_ += n;
  return s;
}

void RecordReader::expectEnd() const {
  if (pos_ != end_) fail("trailing bytes");
}

void RecordReader::fail(const std::string& what) const {
  throw std::runtime_error(origin_ + ": " + what);
}

}  // namespace utm::experiments
