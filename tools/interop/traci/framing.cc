#include "tools/interop/traci/framing.h"

#include <algorithm>

namespace utm::traci {

void AppendCommand(Writer& out, int id, std::span<const std::uint8_t> content) {
  const std::size_t short_length = content.size() + 2;
  if (short_length <= 255) {
    out.UByte(static_cast<int>(short_length));
  } else {
    out.UByte(0);
    out.Int(static_cast<std::int32_t>(content.size() + 6));
  }
  out.UByte(id);
  out.Raw(content);
}

void AppendStatus(Writer& out, int id, int result, std::string_view description) {
  if (description.size() > kMaxStatusDescription) {
    description = description.substr(0, kMaxStatusDescription);
  }
  out.UByte(static_cast<int>(description.size() + 7));
  out.UByte(id);
  out.UByte(result);
  out.String(description);
}

std::vector<std::uint8_t> FrameMessage(std::span<const std::uint8_t> body) {
  Writer w;
  w.Int(static_cast<std::int32_t>(body.size() + 4));
  w.Raw(body);
  return std::move(w.mutable_bytes());
}

CommandCursor::Result CommandCursor::Next(CommandView* out) {
  if (broken_) return Result::kMalformed;
  if (pos_ == body_.size()) return Result::kEnd;
  Reader r(body_.subspan(pos_));
  std::size_t length = static_cast<std::size_t>(r.UByte());
  std::size_t header = 2;
  if (length == 0) {
    const std::int32_t long_length = r.Int();
    header = 6;
    length = long_length < 0 ? 0 : static_cast<std::size_t>(long_length);
  }
  const int id = r.UByte();
  if (!r.ok() || length < header || length > body_.size() - pos_) {
    broken_ = true;
    malformed_id_ = r.ok() ? id : 0;
    return Result::kMalformed;
  }
  out->id = id;
  out->content = body_.subspan(pos_ + header, length - header);
  pos_ += length;
  return Result::kCommand;
}

namespace {

/// Bytes of a too-long message needed to name its first command: the int32 length, then either
/// `ubyte length, ubyte id` or `ubyte 0, int32 length, ubyte id`.
constexpr std::size_t kTooLongHead = 10;

}  // namespace

void MessageAssembler::Feed(std::span<const std::uint8_t> data) {
  const std::size_t skipped = std::min(skip_, data.size());
  skip_ -= skipped;
  buffer_.insert(buffer_.end(), data.begin() + static_cast<std::ptrdiff_t>(skipped), data.end());
}

bool MessageAssembler::first_complete() const {
  if (skip_ > 0) return false;
  const std::size_t available = buffer_.size() - consumed_;
  if (available < 4) return false;
  Reader r{std::span<const std::uint8_t>(buffer_).subspan(consumed_, 4)};
  const std::int32_t length = r.Int();
  if (length < 4) return true;  // invalid: act now
  if (static_cast<std::size_t>(length) > max_) return available >= kTooLongHead;
  return available >= static_cast<std::size_t>(length);
}

MessageAssembler::Result MessageAssembler::Next(std::vector<std::uint8_t>* body) {
  const std::size_t available = buffer_.size() - consumed_;
  if (skip_ > 0 || available < 4) return Result::kNeedMore;
  const std::span<const std::uint8_t> head =
      std::span<const std::uint8_t>(buffer_).subspan(consumed_, std::min(available, kTooLongHead));
  Reader r(head);
  const std::int32_t length = r.Int();
  if (length < 4) return Result::kBadLength;
  const auto size = static_cast<std::size_t>(length);
  if (size > max_) {
    if (available < kTooLongHead) return Result::kNeedMore;
    too_long_ = {size, head[4] != 0 ? head[5] : head[9]};
    const std::size_t have = std::min(available, size);
    consumed_ += have;
    skip_ = size - have;
  } else {
    if (available < size) return Result::kNeedMore;
    const auto begin = buffer_.begin() + static_cast<std::ptrdiff_t>(consumed_);
    body->assign(begin + 4, begin + length);
    consumed_ += size;
  }
  // Compact once the consumed prefix dominates, keeping Feed amortised O(n).
  if (consumed_ == buffer_.size()) {
    buffer_.clear();
    consumed_ = 0;
  } else if (consumed_ > 4096 && consumed_ * 2 > buffer_.size()) {
    buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(consumed_));
    consumed_ = 0;
  }
  return size > max_ ? Result::kTooLong : Result::kMessage;
}

}  // namespace utm::traci
