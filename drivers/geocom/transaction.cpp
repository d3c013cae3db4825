// transaction.cpp: the GeoCOM client's protocol state: numbering, matching and discarding lines.
#include "drivers/geocom/transaction.hpp"

#include <algorithm>
#include <utility>

namespace gyrorts::geocom {

transaction_core::transaction_core(bool with_crc, std::size_t max_line)
    : with_crc_(with_crc), framer_(max_line) {}

void transaction_core::set_next_trid(std::uint16_t trid) noexcept {
  trid_ = trid == 0 ? max_trid : static_cast<std::uint16_t>(std::min(trid, max_trid) - 1);
}

void transaction_core::count_stale() noexcept {
  ++stale_discarded_;
  if (stale_outstanding_ > 0) --stale_outstanding_;
}

std::string transaction_core::start(request message) {
  // Complete lines received before this request is sent answer earlier requests.
  while (auto line = framer_.next()) {
    if (*line) {
      count_stale();
    } else {
      ++lines_rejected_;
    }
  }
  trid_ = trid_ >= max_trid ? std::uint16_t{0} : static_cast<std::uint16_t>(trid_ + 1);
  call_trid_ = trid_;
  in_call_ = true;
  message.trid = trid_;
  return encode_request(message, with_crc_);
}

std::optional<reply> transaction_core::feed(std::string_view bytes) {
  framer_.feed(bytes);
  if (!in_call_) return std::nullopt;
  while (auto line = framer_.next()) {
    if (!*line) {
      ++lines_rejected_;
      continue;
    }
    auto parsed = parse_reply(**line);
    if (!parsed) {
      ++lines_rejected_;
      continue;
    }
    const bool ours = parsed->trid ? *parsed->trid == call_trid_ : stale_outstanding_ == 0;
    if (!ours) {
      count_stale();
      continue;
    }
    in_call_ = false;
    return std::move(*parsed);
  }
  return std::nullopt;
}

void transaction_core::timed_out() noexcept {
  if (!in_call_) return;
  in_call_ = false;
  ++stale_outstanding_;
}

void transaction_core::link_lost() noexcept {
  in_call_ = false;
  framer_.reset();
  stale_outstanding_ = 0;
}

}  // namespace gyrorts::geocom
