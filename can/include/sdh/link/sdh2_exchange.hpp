// SPDX-License-Identifier: Apache-2.0
#pragma once
// The host's request/response tracker for the SDH2 joint controller. Requests wait in a fixed
// queue; one at a time goes on the line and its reply is matched: a binary reply by its command
// code, an ASCII one by its echoed name (and axis), and an `E<n>` is the failure of whatever is
// outstanding. A request without a reply in time is sent again after a resync (" \r\n", then
// input discarded for a drain period), a bounded number of times, as Schunk's library does.
// Driven by the caller's tick: poll() never blocks and all time comes from the caller. Results
// come back from poll(), one at most per call. No allocation after construction, no exceptions.
//
// On RS-232 (ExchangeConfig::binary_crc) binary requests go out with the CRC16 appended and
// binary replies must carry a good one: a reply whose CRC does not match is dropped unread (the
// parser's crc_errors), so its request times out and is sent again; a reply saying the hand got
// the request with a bad CRC (crc_error, binary or E33) is retried at once after the resync, as
// a transmission error and not a refusal. Both are what Schunk's library retries.
//
// A refusal no CRC vouches for (an `E<n>` line always; a binary status other than ok on CAN and
// TCP) is asked once more, after the resync, before it counts: one damaged status byte would
// otherwise read as the hand refusing, and latch a fault. A hand that refuses refuses again.

#include "sdh/link/byte_channel.hpp"
#include "sdh/link/sdh2_commands.hpp"
#include "sdh/link/sdh2_encode.hpp"
#include "sdh/link/sdh2_parser.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

namespace sdh::sdh2 {

struct ExchangeConfig {
  /// How long the reply to each attempt may take, unless the request sets its own. Over CAN a
  /// binary cycle takes about 6 ms (160 per second); the library waits 1 s for `ver`.
  double binary_timeout_s = 0.1;
  double ascii_timeout_s = 1.0;
  /// Sends of one request, the first included, before it fails: the library makes 3.
  std::uint8_t max_attempts = 3;
  /// Input discarded after each resync before sending again: what a late reply needs to arrive
  /// and be thrown away. The library's BinarySync drains 0.5 s.
  double drain_s = 0.5;
  /// Whether the link's binary messages carry a CRC16 both ways: on RS-232 they do.
  BinaryCrc binary_crc = BinaryCrc::none;
};

/// The first unusable field of `config` as a message naming it, or nullptr when it is usable.
const char* first_config_error(const ExchangeConfig& config);

/// The longest request: a name, an axis and 9 values of 14 characters.
constexpr std::size_t kMaxRequestBytes = 160;

/// A request ready to go: its bytes, and what its reply must look like. A binary request's bytes
/// are as on CAN and TCP, without a CRC: the Exchange appends one on a link that has it.
struct Request {
  std::uint32_t tag = 0;  ///< the caller's, handed back in the Result
  Command command = Command::ver;
  Encoding encoding = Encoding::ascii;
  std::int8_t axis = kAllAxes;  ///< an ASCII `name(axis)` request's axis, which the reply echoes
  double timeout_s = 0.0;       ///< per attempt; 0: the configured one for its encoding
  std::uint8_t size = 0;        ///< bytes[0…size) are sent; 0: it could not be encoded
  std::array<std::uint8_t, kMaxRequestBytes> bytes{};
};

/// Requests built with the encoders of sdh2_encode.hpp (size 0 when they refuse).
Request binary_read_request(Command command, std::uint32_t tag);
Request binary_write_request(Command command, std::span<const double, kAxisCount> values, std::uint32_t tag);
Request ascii_read_request(Command command, std::uint32_t tag);
Request ascii_write_request(Command command, std::span<const double> values, std::uint32_t tag);
Request ascii_axis_read_request(Command command, std::uint8_t axis, std::uint32_t tag);
Request ascii_axis_write_request(Command command, std::uint8_t axis, double value, std::uint32_t tag);

enum class Outcome : std::uint8_t {
  completed,       ///< the reply is in Result::reply
  firmware_error,  ///< E<n>, or a binary reply with a status other than ok, twice in a row
                   ///< where no CRC vouches for it: the hand understood and refused;
                   ///< Result::firmware_code says why
  no_reply,        ///< every attempt timed out (or drew only garbled replies, or the hand's crc_error)
};
const char* to_string(Outcome outcome);

struct Result {
  std::uint32_t tag = 0;
  Command command = Command::ver;
  Outcome outcome = Outcome::no_reply;
  ReturnCode firmware_code = ReturnCode::ok;
  std::uint8_t attempts = 0;  ///< sends made, the first included
  Reply reply;                ///< completed and firmware_error: the reply that decided it
};

struct ExchangeCounters {
  std::uint64_t submitted = 0;
  std::uint64_t rejected = 0;  ///< submit() refused: queue full or request not encoded
  std::uint64_t completed = 0;
  std::uint64_t firmware_errors = 0;
  std::uint64_t no_reply_failures = 0;
  std::uint64_t timeouts = 0;  ///< attempts that timed out, retried or not
  std::uint64_t retries = 0;   ///< sends after the first
  std::uint64_t resyncs = 0;   ///< " \r\n" sent
  std::uint64_t bytes_received = 0;
  std::uint64_t bytes_drained = 0;          ///< received while draining, thrown away unread
  std::uint64_t unexpected_replies = 0;     ///< replies with nothing outstanding, or not its reply
  std::uint64_t garbled_replies = 0;        ///< its binary reply, but with NaN or infinite values: ignored
  std::uint64_t crc_refusals = 0;           ///< crc_error from the hand: the request arrived damaged, sent again
  std::uint64_t refusals_asked_again = 0;   ///< refusals without a CRC, sent again to be sure
  std::uint64_t refusals_not_repeated = 0;  ///< of those, answered without a refusal the second time
};

class Exchange {
 public:
  static constexpr std::size_t kQueueCapacity = 8;
  /// poll() reads at most this much, so a babbling line cannot stretch a tick.
  static constexpr std::size_t kMaxReceiveBytesPerPoll = 4096;

  /// `config` should pass first_config_error(); max_attempts 0 is taken as 1.
  explicit Exchange(const ExchangeConfig& config = {});

  /// Queues `request`; false (and counted) when the queue is full or the request has no bytes.
  bool submit(const Request& request);

  /// Resync before the next request: " \r\n", then the drain. What connecting starts with, since
  /// the line may hold a crashed client's half command and the replies to it.
  void request_resync() { resync_requested_ = true; }

  /// Sends, receives and times out; returns the result of a request when one is decided.
  /// Call every tick with the current time on a monotonic clock.
  [[nodiscard]] std::optional<Result> poll(double now_s, link::ByteChannel& channel);

  /// Nothing queued, outstanding, draining or about to resync.
  bool idle() const;
  std::size_t queued() const { return queued_; }
  /// The tag of the request on the line (its reply awaited), if any, and when its latest attempt
  /// was handed to the channel.
  std::optional<std::uint32_t> outstanding_tag() const;
  double sent_s() const { return sent_s_; }

  const ExchangeCounters& counters() const { return counters_; }
  ReplyCounters parser_counters() const { return parser_.counters(); }

 private:
  enum class Phase : std::uint8_t {
    idle,      // nothing outstanding
    awaiting,  // current_ sent (or being sent), waiting for its reply until deadline_s_
    draining,  // resync sent (or being sent), discarding input until deadline_s_
  };

  void receive(double now_s, link::ByteChannel& channel, std::optional<Result>& result);
  void dispatch(const Reply& reply, double now_s, std::optional<Result>& result);
  bool is_reply_to_current(const Reply& reply) const;
  /// A refusal of the request on the line: asked once more when no CRC vouches for it, else final.
  void refused(const Reply& reply, double now_s, std::optional<Result>& result);
  void finish(Outcome outcome, ReturnCode firmware_code, const Reply& reply, std::optional<Result>& result);
  void time_out(double now_s, std::optional<Result>& result);
  /// The attempt on the line failed (timed out, or the hand heard it damaged): resync and send
  /// again, or give up after the last attempt.
  void attempt_failed(double now_s, std::optional<Result>& result);
  void start_queued_work(double now_s);
  void start_next(double now_s);
  void send_current(double now_s);
  void start_drain(double now_s, bool retry_after);
  void end_drain(double now_s);
  double timeout_of(const Request& request) const;
  void load(std::span<const std::uint8_t> bytes);
  void flush(link::ByteChannel& channel);
  bool outbox_empty() const { return outbox_sent_ == outbox_size_; }

  ExchangeConfig config_;
  std::array<Request, kQueueCapacity> queue_{};
  std::size_t queue_head_ = 0;
  std::size_t queued_ = 0;

  Phase phase_ = Phase::idle;
  Request current_{};
  std::uint8_t attempts_ = 0;
  double deadline_s_ = 0.0;
  double sent_s_ = 0.0;
  bool retry_after_drain_ = false;
  bool asked_again_ = false;  ///< the request on the line is a refusal's second asking
  bool resync_requested_ = false;

  // Bytes handed to the channel only in part wait here. At most one request and one resync
  // behind it: a resync can follow a request cut short, never precede an unsent one.
  std::array<std::uint8_t, kMaxRequestBytes + kResyncBytes> outbox_{};
  std::size_t outbox_size_ = 0;
  std::size_t outbox_sent_ = 0;

  ReplyParser parser_;
  ExchangeCounters counters_;
};

}  // namespace sdh::sdh2
