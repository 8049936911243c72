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

bool MessageAssembler::first_complete() const {
  const std::size_t available = buffer_.size() - consumed_;
  if (available < 4) return false;
  Reader r{std::span<const std::uint8_t>(buffer_).subspan(consumed_, 4)};
  const std::int32_t length = r.Int();
  if (length < 4 || static_cast<std::size_t>(length) > max_) return true;  // invalid: act now
  return available >= static_cast<std::size_t>(length);
}

MessageAssembler::Result MessageAssembler::Next(std::vector<std::uint8_t>* body) {
  const std::size_t available = buffer_.size() - consumed_;
  if (available < 4) return Result::kNeedMore;
  Reader r{std::span<const std::uint8_t>(buffer_).subspan(consumed_, 4)};
  const std::int32_t length = r.Int();
  if (length < 4 || static_cast<std::size_t>(length) > max_) return Result::kBadLength;
  if (available < static_cast<std::size_t>(length)) return Result::kNeedMore;
  const auto begin = buffer_.begin() + static_cast<std::ptrdiff_t>(consumed_);
  body->assign(begin + 4, begin + length);
  consumed_ += static_cast<std::size_t>(length);
  // Compact once the consumed prefix dominates, keeping Feed amortised O(n).
  if (consumed_ == buffer_.size()) {
    buffer_.clear();
    consumed_ = 0;
  } else if (consumed_ > 4096 && consumed_ * 2 > buffer_.size()) {
    buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(consumed_));
    consumed_ = 0;
  }
  return Result::kMessage;
}

}  // namespace utm::traci
