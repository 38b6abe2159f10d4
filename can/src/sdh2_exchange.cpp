// SPDX-License-Identifier: Apache-2.0
#include "sdh/link/sdh2_exchange.hpp"

#include <algorithm>
#include <cmath>

namespace sdh::sdh2 {

namespace {

Request addressed(Command command, Encoding encoding, std::int8_t axis, std::uint32_t tag) {
  Request request;
  request.tag = tag;
  request.command = command;
  request.encoding = encoding;
  request.axis = axis;
  return request;
}

// Encoders return at most kMaxRequestBytes for a buffer of that size.
std::uint8_t request_size(std::size_t encoded) { return static_cast<std::uint8_t>(encoded); }

bool positive_finite(double value) { return std::isfinite(value) && value > 0.0; }

}  // namespace

const char* first_config_error(const ExchangeConfig& config) {
  if (!positive_finite(config.binary_timeout_s)) return "binary_timeout_s must be > 0";
  if (!positive_finite(config.ascii_timeout_s)) return "ascii_timeout_s must be > 0";
  if (config.max_attempts < 1) return "max_attempts must be at least 1";
  if (!(std::isfinite(config.drain_s) && config.drain_s >= 0.0)) return "drain_s must be >= 0";
  return nullptr;
}

Request binary_read_request(Command command, std::uint32_t tag) {
  Request r = addressed(command, Encoding::binary, kAllAxes, tag);
  r.size = request_size(encode_binary_read(r.bytes, command));
  return r;
}

Request binary_write_request(Command command, std::span<const double, kAxisCount> values, std::uint32_t tag) {
  Request r = addressed(command, Encoding::binary, kAllAxes, tag);
  r.size = request_size(encode_binary_write(r.bytes, command, values));
  return r;
}

Request ascii_read_request(Command command, std::uint32_t tag) {
  Request r = addressed(command, Encoding::ascii, kAllAxes, tag);
  r.size = request_size(encode_ascii_read(r.bytes, command));
  return r;
}

Request ascii_write_request(Command command, std::span<const double> values, std::uint32_t tag) {
  Request r = addressed(command, Encoding::ascii, kAllAxes, tag);
  r.size = request_size(encode_ascii_write(r.bytes, command, values));
  return r;
}

Request ascii_axis_read_request(Command command, std::uint8_t axis, std::uint32_t tag) {
  Request r = addressed(command, Encoding::ascii, static_cast<std::int8_t>(axis), tag);
  r.size = request_size(encode_ascii_axis_read(r.bytes, command, axis));
  return r;
}

Request ascii_axis_write_request(Command command, std::uint8_t axis, double value, std::uint32_t tag) {
  Request r = addressed(command, Encoding::ascii, static_cast<std::int8_t>(axis), tag);
  r.size = request_size(encode_ascii_axis_write(r.bytes, command, axis, value));
  return r;
}

const char* to_string(Outcome outcome) {
  switch (outcome) {
    case Outcome::completed: return "completed";
    case Outcome::firmware_error: return "firmware_error";
    case Outcome::no_reply: return "no_reply";
  }
  return "unknown";
}

Exchange::Exchange(const ExchangeConfig& config) : config_(config), parser_(config.binary_crc) {
  config_.max_attempts = std::max<std::uint8_t>(config_.max_attempts, 1);
}

bool Exchange::submit(const Request& request) {
  if (request.size == 0 || request.size > kMaxRequestBytes || queued_ == kQueueCapacity) {
    ++counters_.rejected;
    return false;
  }
  Request& queued = queue_[(queue_head_ + queued_) % kQueueCapacity];
  queued = request;
  if (queued.encoding == Encoding::binary && config_.binary_crc == BinaryCrc::crc16) {
    const std::size_t size = append_crc(queued.bytes, queued.size);
    if (size == 0) {
      ++counters_.rejected;
      return false;
    }
    queued.size = static_cast<std::uint8_t>(size);
  }
  ++queued_;
  ++counters_.submitted;
  return true;
}

bool Exchange::idle() const { return phase_ == Phase::idle && queued_ == 0 && !resync_requested_; }

std::optional<std::uint32_t> Exchange::outstanding_tag() const {
  if (phase_ != Phase::awaiting) return std::nullopt;
  return current_.tag;
}

std::optional<Result> Exchange::poll(double now_s, link::ByteChannel& channel) {
  std::optional<Result> result;
  // A requested resync starts before anything is read, so stale input is drained, not parsed.
  if (phase_ == Phase::idle && resync_requested_) start_queued_work(now_s);
  flush(channel);
  receive(now_s, channel, result);
  // A reply that arrived by now counts even when the deadline is now: replies are read first.
  if (phase_ == Phase::awaiting && now_s >= deadline_s_) {
    time_out(now_s, result);
  } else if (phase_ == Phase::draining && now_s >= deadline_s_ && outbox_empty()) {
    // The resync must be on the wire before the drain can end, or the retry would follow it.
    end_drain(now_s);
  }
  if (phase_ == Phase::idle) start_queued_work(now_s);
  flush(channel);
  return result;
}

void Exchange::start_queued_work(double now_s) {
  if (resync_requested_) {
    resync_requested_ = false;
    start_drain(now_s, /*retry_after=*/false);
  } else if (queued_ > 0) {
    start_next(now_s);
  }
}

void Exchange::receive(double now_s, link::ByteChannel& channel, std::optional<Result>& result) {
  std::array<std::uint8_t, 256> chunk{};
  std::size_t total = 0;
  while (total < kMaxReceiveBytesPerPoll) {
    // After each round the parser's queue holds at most a partial binary message (under 32
    // bytes; a partial line sits in its own buffer), so there is always room for a whole chunk.
    const std::size_t room = phase_ == Phase::draining ? chunk.size() : std::min(chunk.size(), parser_.free_space());
    const std::size_t n = channel.receive(std::span(chunk).first(room));
    if (n == 0) break;
    total += n;
    counters_.bytes_received += n;
    if (phase_ == Phase::draining) {
      counters_.bytes_drained += n;
      continue;
    }
    parser_.feed(std::span(chunk).first(n));
    Reply reply;
    while (parser_.next(reply)) dispatch(reply, now_s, result);
  }
}

void Exchange::dispatch(const Reply& reply, double now_s, std::optional<Result>& result) {
  // Nothing can answer a request before all of it is on the wire.
  if (phase_ != Phase::awaiting || !outbox_empty()) {
    ++counters_.unexpected_replies;
    return;
  }
  const bool crc_refusal =
      reply.status == ReturnCode::crc_error &&
      (reply.kind == ReplyKind::error || (reply.kind == ReplyKind::binary && is_reply_to_current(reply)));
  if (crc_refusal) {
    // The hand heard something else than was sent: a transmission error, retried as a lost reply.
    ++counters_.crc_refusals;
    attempt_failed(now_s, result);
    return;
  }
  if (reply.kind == ReplyKind::error) {
    refused(reply, now_s, result);
    return;
  }
  if (!is_reply_to_current(reply)) {
    ++counters_.unexpected_replies;
    return;
  }
  if (reply.non_finite_mask != 0) {
    // Most likely bytes of something else framed as this reply: wait, and retry on the timeout.
    ++counters_.garbled_replies;
    return;
  }
  if (reply.status != ReturnCode::ok) {
    refused(reply, now_s, result);
    return;
  }
  if (asked_again_) ++counters_.refusals_not_repeated;
  finish(Outcome::completed, ReturnCode::ok, reply, result);
}

void Exchange::refused(const Reply& reply, double now_s, std::optional<Result>& result) {
  const bool vouched = reply.kind == ReplyKind::binary && config_.binary_crc != BinaryCrc::none;
  if (!vouched && !asked_again_ && attempts_ < config_.max_attempts) {
    asked_again_ = true;
    ++counters_.refusals_asked_again;
    start_drain(now_s, /*retry_after=*/true);
    return;
  }
  finish(Outcome::firmware_error, reply.status, reply, result);
}

bool Exchange::is_reply_to_current(const Reply& reply) const {
  if (reply.command != current_.command) return false;
  if (current_.encoding == Encoding::binary) return reply.kind == ReplyKind::binary;
  return reply.kind == ReplyKind::ascii && reply.axis == current_.axis;
}

void Exchange::finish(Outcome outcome, ReturnCode firmware_code, const Reply& reply, std::optional<Result>& result) {
  result = Result{current_.tag, current_.command, outcome, firmware_code, attempts_, reply};
  if (outcome == Outcome::completed) ++counters_.completed;
  if (outcome == Outcome::firmware_error) ++counters_.firmware_errors;
  phase_ = Phase::idle;
}

void Exchange::time_out(double now_s, std::optional<Result>& result) {
  ++counters_.timeouts;
  attempt_failed(now_s, result);
}

void Exchange::attempt_failed(double now_s, std::optional<Result>& result) {
  if (attempts_ < config_.max_attempts) {
    start_drain(now_s, /*retry_after=*/true);
    return;
  }
  result = Result{current_.tag, current_.command, Outcome::no_reply, ReturnCode::ok, attempts_, Reply{}};
  ++counters_.no_reply_failures;
  // A late reply may still come: drain it before the next request could take it for its own.
  start_drain(now_s, /*retry_after=*/false);
}

void Exchange::start_next(double now_s) {
  current_ = queue_[queue_head_];
  queue_head_ = (queue_head_ + 1) % kQueueCapacity;
  --queued_;
  attempts_ = 0;
  asked_again_ = false;
  send_current(now_s);
}

void Exchange::send_current(double now_s) {
  if (attempts_ > 0) ++counters_.retries;
  ++attempts_;
  load(std::span(current_.bytes).first(current_.size));
  phase_ = Phase::awaiting;
  sent_s_ = now_s;
  deadline_s_ = now_s + timeout_of(current_);
}

void Exchange::start_drain(double now_s, bool retry_after) {
  std::array<std::uint8_t, kResyncBytes> resync{};
  load(std::span(resync).first(encode_resync(resync)));
  ++counters_.resyncs;
  phase_ = Phase::draining;
  deadline_s_ = now_s + config_.drain_s;
  retry_after_drain_ = retry_after;
}

void Exchange::end_drain(double now_s) {
  // Whatever the parser held when the drain began is the tail of a reply that will never be whole.
  parser_.discard_pending();
  if (retry_after_drain_) {
    send_current(now_s);
  } else {
    phase_ = Phase::idle;
  }
}

double Exchange::timeout_of(const Request& request) const {
  if (request.timeout_s > 0.0) return request.timeout_s;
  return request.encoding == Encoding::binary ? config_.binary_timeout_s : config_.ascii_timeout_s;
}

void Exchange::load(std::span<const std::uint8_t> bytes) {
  // Unsent bytes move to the front; by the outbox's sizing the new ones always fit behind them.
  const std::size_t unsent = outbox_size_ - outbox_sent_;
  std::copy_n(outbox_.begin() + static_cast<std::ptrdiff_t>(outbox_sent_), unsent, outbox_.begin());
  const std::size_t fitting = std::min(bytes.size(), outbox_.size() - unsent);
  std::copy_n(bytes.begin(), fitting, outbox_.begin() + static_cast<std::ptrdiff_t>(unsent));
  outbox_sent_ = 0;
  outbox_size_ = unsent + fitting;
}

void Exchange::flush(link::ByteChannel& channel) {
  if (outbox_empty()) return;
  outbox_sent_ += channel.send(std::span(outbox_).subspan(outbox_sent_, outbox_size_ - outbox_sent_));
}

}  // namespace sdh::sdh2
