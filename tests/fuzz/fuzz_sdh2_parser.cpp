// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: arbitrary bytes, cut into chunks the input itself chooses, into the host's
// reply parser, the hand's request parser and the host's exchange (as the hand's output). Every
// reply and request returned must have possible fields, every byte and line must be accounted
// for, and the exchange's results must agree with its counters. The first byte's low bit says
// whether the link carries the CRC16 of RS-232 on its binary messages.
//
//   clang++-14 -std=c++20 -g -O1 -fsanitize=fuzzer,address,undefined -I can/include \
//     tests/fuzz/fuzz_sdh2_parser.cpp can/src/sdh2_*.cpp -o /tmp/fuzz_sdh2
#include "sdh/link/memory_channel.hpp"
#include "sdh/link/sdh2_exchange.hpp"
#include "sdh/link/sdh2_hand_parser.hpp"
#include "sdh/link/sdh2_parser.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <span>

using namespace sdh::sdh2;

namespace {

void require(bool condition, const char* what) {
  if (condition) return;
  std::fprintf(stderr, "invariant broken: %s\n", what);
  std::abort();
}

bool valid_axis(std::int8_t axis) { return axis == kAllAxes || (axis >= 0 && axis < static_cast<int>(kAxisCount)); }

void check(const Reply& r) {
  require(r.kind == ReplyKind::binary || r.kind == ReplyKind::ascii || r.kind == ReplyKind::error, "reply kind");
  require(is_return_code(static_cast<std::uint8_t>(r.status)), "reply status is a return code");
  require(valid_axis(r.axis), "reply axis");
  require(r.text_length <= kMaxReplyTextBytes, "reply text bound");
  for (std::size_t i = r.value_count; i < kMaxValues; ++i) require(r.values[i] == 0.0, "values past the count are 0");
  switch (r.kind) {
    case ReplyKind::binary:
      require(is_command_code(static_cast<std::uint8_t>(r.command)), "binary reply command");
      require(r.value_count <= kAxisCount, "binary reply has at most 7 values");
      require(r.axis == kAllAxes, "binary reply has no axis");
      require(r.text_length == 0, "binary reply has no text");
      require((r.non_finite_mask >> r.value_count) == 0, "non-finite flags only on valid values");
      for (std::size_t i = 0; i < r.value_count; ++i)
        require(std::isfinite(r.values[i]) != (((r.non_finite_mask >> i) & 1u) != 0), "non-finite flags exact");
      break;
    case ReplyKind::ascii:
      require(is_command_code(static_cast<std::uint8_t>(r.command)), "ascii reply command");
      require(r.status == ReturnCode::ok, "ascii reply status ok");
      require(r.value_count <= kMaxValues, "ascii reply value count");
      require(r.non_finite_mask == 0, "ascii reply not flagged");
      for (std::size_t i = 0; i < r.value_count; ++i) require(std::isfinite(r.values[i]), "ascii values finite");
      break;
    case ReplyKind::error:
      require(r.status != ReturnCode::ok, "an error is not ok");
      require(r.value_count == 0 && r.non_finite_mask == 0 && r.axis == kAllAxes, "an error has no values");
      break;
  }
}

void check(const ReceivedRequest& q) {
  require(q.encoding == Encoding::ascii || q.encoding == Encoding::binary, "request encoding");
  require(is_return_code(static_cast<std::uint8_t>(q.error)), "request error is a return code");
  require(valid_axis(q.axis), "request axis");
  require(q.value_count <= (q.encoding == Encoding::binary ? kAxisCount : kMaxValues), "request value count");
  if (q.command) require(is_command_code(static_cast<std::uint8_t>(*q.command)), "request command");
  require(q.command.has_value() || (q.encoding == Encoding::ascii &&
                                    (q.error == ReturnCode::cmd_unknown || q.error == ReturnCode::cmd_format_error)),
          "only a refused ASCII line lacks a command");
  if (q.error != ReturnCode::ok) require(q.value_count == 0, "a refused request has no values");
  for (std::size_t i = 0; i < kMaxValues; ++i) {
    if (i < q.value_count)
      require(std::isfinite(q.values[i]), "request values finite");
    else
      require(q.values[i] == 0.0, "request values past the count are 0");
  }
}

void check(const FrameCounters& f, std::size_t pending, std::uint64_t fed) {
  require(f.bytes_fed == fed, "bytes_fed counts what was taken");
  require(f.bytes_fed == f.bytes_in_frames + f.bytes_dropped + pending, "every byte accounted for");
  require(f.bytes_dropped >= f.garbage_bytes + f.bad_binary_headers, "dropped covers garbage and headers");
  require(pending <= Framer::kInputCapacity + Framer::kMaxLineBytes, "pending is bounded");
}

void check(const ReplyParser& p, std::uint64_t fed) {
  const ReplyCounters c = p.counters();
  check(c.frames, p.pending_bytes(), fed);
  require(c.frames.lines == c.ascii_replies + c.error_replies + c.debug_lines + c.empty_lines + c.malformed_lines +
                                c.unknown_names + c.bad_number_lines,
          "every reply line accounted for");
  require(c.frames.binary_messages == c.binary_replies + c.crc_errors, "every binary reply accounted for");
  require(c.crc_errors == c.frames.bad_crcs, "every bad CRC refused");
  require(c.non_finite_replies <= c.binary_replies, "non-finite replies are binary replies");
}

void check(const RequestParser& p, std::uint64_t fed) {
  const RequestCounters c = p.counters();
  check(c.frames, p.pending_bytes(), fed);
  require(c.frames.lines == c.ascii_requests + c.empty_lines, "every request line accounted for");
  require(c.frames.binary_messages == c.binary_requests, "every binary request accounted for");
  require(c.unknown_commands + c.malformed_requests + c.non_finite_requests + c.crc_errors <=
              c.ascii_requests + c.binary_requests,
          "refusals are requests");
  require(c.crc_errors == c.frames.bad_crcs, "every bad CRC refused");
}

// Feeds all of `piece`, taking out whatever the parser completes whenever it is full.
template <typename Parser, typename Item>
void feed_all(Parser& parser, std::span<const std::uint8_t> piece, std::uint64_t& fed) {
  Item item;
  while (!piece.empty()) {
    const std::size_t taken = parser.feed(piece);
    fed += taken;
    piece = piece.subspan(taken);
    while (parser.next(item)) check(item);
  }
}

std::uint32_t next_random(std::uint32_t& state) {
  state ^= state << 13;
  state ^= state >> 17;
  state ^= state << 5;
  return state;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return 0;
  // The first two bytes seed the chunking; the rest is the stream.
  std::uint32_t state = (std::uint32_t{data[0]} | (std::uint32_t{data[1]} << 8)) * 2654435761u | 1u;
  const std::span<const std::uint8_t> stream(data + 2, size - 2);

  const BinaryCrc crc = (data[0] & 1u) != 0 ? BinaryCrc::crc16 : BinaryCrc::none;
  ReplyParser replies(crc);
  RequestParser requests(crc);
  std::uint64_t reply_bytes_fed = 0, request_bytes_fed = 0;

  sdh::link::MemoryPipe pipe;
  ExchangeConfig config;
  config.binary_crc = crc;
  Exchange exchange(config);
  std::uint64_t results = 0;
  double now_s = 0.0;
  const std::array<double, kAxisCount> targets{0, -10, 10, -10, 10, -10, 10};

  std::size_t at = 0;
  while (at < stream.size()) {
    const std::uint32_t r = next_random(state);
    const std::size_t chunk = std::min<std::size_t>(1 + r % 48, stream.size() - at);
    const auto piece = stream.subspan(at, chunk);
    at += chunk;

    feed_all<ReplyParser, Reply>(replies, piece, reply_bytes_fed);
    feed_all<RequestParser, ReceivedRequest>(requests, piece, request_bytes_fed);
    if ((r >> 8) % 64 == 0) {
      replies.discard_pending();
      requests.discard_pending();
    }
    check(replies, reply_bytes_fed);
    check(requests, request_bytes_fed);

    // The same bytes as the hand's answers to whatever the exchange asks.
    if (exchange.queued() == 0) {
      switch ((r >> 16) % 3) {
        case 0: exchange.submit(binary_read_request(Command::pos, r)); break;
        case 1: exchange.submit(binary_write_request(Command::p, targets, r)); break;
        default: exchange.submit(ascii_axis_read_request(Command::p, static_cast<std::uint8_t>(r % 7), r)); break;
      }
    }
    pipe.hand().send(piece);
    now_s += ((r >> 24) % 64) * 0.005;
    if (const std::optional<Result> result = exchange.poll(now_s, pipe.host())) {
      ++results;
      require(result->attempts >= 1 && result->attempts <= ExchangeConfig{}.max_attempts, "attempts bounded");
      if (result->outcome == Outcome::completed) {
        check(result->reply);
        require(result->reply.command == result->command && result->reply.non_finite_mask == 0 &&
                    result->reply.status == ReturnCode::ok,
                "a completion is the reply to its request");
      }
      if (result->outcome == Outcome::firmware_error) require(result->firmware_code != ReturnCode::ok, "error code");
    }
    std::array<std::uint8_t, 256> sink{};
    while (pipe.hand().receive(sink) > 0) {
    }
    const ExchangeCounters& c = exchange.counters();
    require(c.completed + c.firmware_errors + c.no_reply_failures == results, "results agree with counters");
    require(results <= c.submitted, "no result without a request");
  }

  replies.discard_pending();
  requests.discard_pending();
  check(replies, reply_bytes_fed);
  check(requests, request_bytes_fed);
  require(replies.pending_bytes() == 0 && requests.pending_bytes() == 0, "discard leaves nothing");
  return 0;
}
