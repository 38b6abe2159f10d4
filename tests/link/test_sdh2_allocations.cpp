// SPDX-License-Identifier: Apache-2.0
// The SDH2 codec never touches the heap once constructed: counted over a session with a hand
// that answers, drops, refuses and garbles, and over a parser fed bad input of every kind.
#include "allocation_counter.hpp"

#include "sdh/link/memory_channel.hpp"
#include "sdh/link/sdh2_encode.hpp"
#include "sdh/link/sdh2_exchange.hpp"
#include "sdh/link/sdh2_hand_encode.hpp"
#include "sdh/link/sdh2_hand_parser.hpp"
#include "sdh/link/sdh2_parser.hpp"

#include <catch2/catch.hpp>

#include <array>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <memory>
#include <string_view>
#include <vector>

using namespace sdh::sdh2;
using namespace sdh::test;

namespace {

// Answers request i: every fifth is dropped, every seventh refused, every eleventh garbled.
void answer(const ReceivedRequest& request, std::uint64_t i, sdh::link::ByteChannel& channel) {
  std::array<std::uint8_t, 160> out{};
  std::size_t n = 0;
  const std::array<double, 7> angles{0, -10, 10, -10, 10, -10, 10};
  const std::array<double, 7> garbled{0, -10, std::numeric_limits<double>::quiet_NaN(), -10, 10, -10, 10};
  if (i % 5 == 4) return;
  if (i % 7 == 6) {
    n = encode_error_reply(out, ReturnCode::range_error);
  } else if (request.encoding == Encoding::binary) {
    n = encode_binary_response(out, *request.command, ReturnCode::ok, i % 11 == 10 ? garbled : angles);
  } else if (request.command == Command::ver) {
    n = encode_ascii_text_reply(out, Command::ver, "0.0.3.1");
  } else {
    n = encode_ascii_reply(out, *request.command, angles);
  }
  channel.send(std::span(out).first(n));
}

}  // namespace

TEST_CASE("a long session through the exchange allocates nothing", "[sdh2][allocations]") {
  auto pipe = std::make_unique<sdh::link::MemoryPipe>();
  ExchangeConfig config;
  // Short, so that 20 s hold thousands of requests, timeouts and retries.
  config.binary_timeout_s = 0.02;
  config.ascii_timeout_s = 0.02;
  config.drain_s = 0.01;
  auto exchange = std::make_unique<Exchange>(config);
  auto hand = std::make_unique<RequestParser>();
  const std::array<double, 7> targets{0, -10, 10, -10, 10, -10, 10};
  std::uint64_t answered = 0, results = 0, completed = 0;
  std::uint32_t tag = 0;

  start_counting_allocations();
  for (int ms = 0; ms < 20000; ++ms) {
    const double now_s = ms * 1e-3;
    if (exchange->queued() < 2) {
      switch (tag % 4) {
        case 0: exchange->submit(binary_read_request(Command::pos, tag)); break;
        case 1: exchange->submit(binary_write_request(Command::p, targets, tag)); break;
        case 2: exchange->submit(ascii_read_request(Command::ver, tag)); break;
        default: exchange->submit(ascii_write_request(Command::v, targets, tag)); break;
      }
      ++tag;
    }
    if (const std::optional<Result> result = exchange->poll(now_s, pipe->host())) {
      ++results;
      if (result->outcome == Outcome::completed) ++completed;
    }
    std::array<std::uint8_t, 64> chunk{};
    while (const std::size_t n = pipe->hand().receive(chunk)) {
      hand->feed(std::span(chunk).first(n));
      ReceivedRequest request;
      while (hand->next(request)) answer(request, answered++, pipe->hand());
    }
  }
  const std::size_t counted = stop_counting_allocations();

  CHECK(counted == 0);
  CHECK(completed > 1000);
  CHECK(results > completed);  // refusals and failures happened too
  CHECK(exchange->counters().timeouts > 0);
  CHECK(exchange->counters().garbled_replies > 0);
  CHECK(exchange->counters().refusals_asked_again > 0);
}

TEST_CASE("parsing bad input of every kind allocates nothing", "[sdh2][allocations]") {
  auto parser = std::make_unique<ReplyParser>();
  auto requests = std::make_unique<RequestParser>();
  constexpr std::string_view kBad =
      "@debug\r\nVLIM=83,abc\r\nvlim=1\r\nE99\r\nE24\r\nFOO=1\r\nP(9)=1\r\n\x01\x02VER=0.0.3.1\r\n"
      "TEMP=1,2,3,4,5,6,7,8,9,10\r\n\xff\xfe\x83\x1e\x07\x25p(3)=1\r\nxx";
  const auto bytes = std::span(reinterpret_cast<const std::uint8_t*>(kBad.data()), kBad.size());
  std::uint64_t delivered = 0;

  start_counting_allocations();
  for (int round = 0; round < 2000; ++round) {
    for (std::size_t at = 0; at < bytes.size(); at += 7) {
      const auto piece = bytes.subspan(at, std::min<std::size_t>(7, bytes.size() - at));
      parser->feed(piece);
      requests->feed(piece);
      Reply reply;
      while (parser->next(reply)) ++delivered;
      ReceivedRequest request;
      while (requests->next(request)) ++delivered;
    }
    if (round % 100 == 0) {
      parser->discard_pending();
      requests->discard_pending();
    }
  }
  const std::size_t counted = stop_counting_allocations();

  CHECK(counted == 0);
  CHECK(delivered > 0);
  CHECK(parser->counters().bad_number_lines > 0);
  CHECK(parser->counters().frames.bad_binary_headers > 0);
}
