// transaction.hpp: the GeoCOM client's protocol state, pure (no I/O): trids, framing, stale
// replies.
#pragma once

#include "drivers/geocom/codec.hpp"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace gyrorts::geocom {

// Everything the client decides about the bytes on one link, without sockets, timers or threads.
// The I/O loop (client.cpp) writes what start() returns, hands every chunk it reads to feed()
// until a reply comes out, and tells the core when the deadline came first (timed_out) or the
// link went away (link_lost). One call at a time, as the protocol has it.
//
// The rules:
// - Transaction ids count 0, 1, ..., 32767 and then start at 0 again.
// - start() discards the complete lines already received: they answer earlier requests, and each
//   counts as a stale reply (a line the framer refused counts as rejected). A partial line stays:
//   its end is still to come.
// - During a call, a line that is not a reply (too long, malformed, a CRC mismatch) is rejected
//   and skipped. A reply with another trid is stale and skipped. A reply without a trid is taken
//   as the call's own only when no stale reply is outstanding; otherwise it is stale.
// - A timed-out call's reply may still come: timed_out() adds one outstanding stale reply, and
//   each stale reply discarded takes one off (never below zero). link_lost() forgets them, with
//   every byte buffered.
class transaction_core {
 public:
  explicit transaction_core(bool with_crc = false,
                            std::size_t max_line = line_framer::default_max_line);

  // Starts a call: gives `message` the next trid and returns the bytes to send (CR LF included,
  // with the CRC field when the core was made with_crc). A call still in progress is abandoned.
  std::string start(request message);

  // Takes bytes received from the link. Returns the current call's reply once its line is
  // complete, which ends the call; lines after it stay buffered for the next start(). Outside a
  // call the bytes are only buffered.
  std::optional<reply> feed(std::string_view bytes);

  // The current call's deadline passed with no reply: the call ends and its reply, should it
  // come later, will be discarded. Does nothing outside a call.
  void timed_out() noexcept;

  // The link closed or was replaced: the call (if any) ends; buffered bytes and outstanding stale
  // replies are forgotten (a new connection does not carry the old one's replies).
  void link_lost() noexcept;

  bool in_call() const noexcept { return in_call_; }
  // The trid of the last call started (32767 before the first one, so that the first gets 0).
  std::uint16_t last_trid() const noexcept { return trid_; }
  // The trid the next call gets; values above 32767 are taken as 32767.
  void set_next_trid(std::uint16_t trid) noexcept;

  std::uint32_t stale_outstanding() const noexcept { return stale_outstanding_; }
  std::uint64_t stale_discarded() const noexcept { return stale_discarded_; }
  std::uint64_t lines_rejected() const noexcept { return lines_rejected_; }
  // Bytes of the incomplete line being assembled.
  std::size_t pending() const noexcept { return framer_.pending(); }

 private:
  void count_stale() noexcept;

  bool with_crc_;
  line_framer framer_;
  bool in_call_ = false;
  std::uint16_t call_trid_ = 0;    // the trid sent by the call in progress
  std::uint16_t trid_ = max_trid;  // the last trid given out
  std::uint32_t stale_outstanding_ = 0;
  std::uint64_t stale_discarded_ = 0;
  std::uint64_t lines_rejected_ = 0;
};

}  // namespace gyrorts::geocom
