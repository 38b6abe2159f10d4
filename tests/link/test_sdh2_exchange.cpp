// SPDX-License-Identifier: Apache-2.0
// The host's request/response tracker against a scripted hand on the other end of a MemoryPipe.
// The hand reads requests with the hand-side parser and answers with bytes written by hand.
#include "sdh/link/memory_channel.hpp"
#include "sdh/link/sdh2_exchange.hpp"
#include "sdh/link/sdh2_hand_encode.hpp"
#include "sdh/link/sdh2_hand_parser.hpp"

#include "bytes.hpp"

#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

using namespace sdh::sdh2;
using namespace sdh::test;
using Catch::Detail::Approx;
using sdh::link::ByteChannel;
using sdh::link::MemoryPipe;

namespace {

const Bytes kPosRead = hex("83 01 00");
const Bytes kResync = hex("20 0d 0a");
const Bytes kPosReply = hex("83 1e 07 00 00000000 000020c1 00002041 000020c1 00002041 000020c1 00002041");
const Bytes kNanPosReply = hex("83 1e 07 00 00000000 0000c07f 00002041 000020c1 00002041 000020c1 00002041");
const Bytes kStateReply = hex("84 1e 07 00 00000000 0000803f 0000803f 00000000 00000000 0000c040 0000e040");
const Bytes kRefusedPReply = hex("85 1e 00 18 00000000 00000000 00000000 00000000 00000000 00000000 00000000");
const std::array<double, 7> kWorkedExample{0, -10, 10, -10, 10, -10, 10};

struct Answer {
  Bytes bytes;           // nothing: stay silent
  double delay_s = 0.0;  // sent this long after the request arrived
};

// The hand: records every byte the host sent and every request it parsed, and answers request
// number i (from 0) with respond(request, i).
class FakeHand {
 public:
  explicit FakeHand(ByteChannel& channel) : channel_(channel) {}

  std::function<Answer(const ReceivedRequest&, int)> respond = [](const ReceivedRequest&, int) { return Answer{}; };
  Bytes raw;
  std::vector<ReceivedRequest> requests;
  RequestParser parser;

  void serve(double now_s) {
    std::array<std::uint8_t, 256> chunk{};
    while (const std::size_t n = channel_.receive(chunk)) {
      raw.insert(raw.end(), chunk.begin(), chunk.begin() + static_cast<long>(n));
      parser.feed(std::span(chunk).first(n));
      ReceivedRequest request;
      while (parser.next(request)) {
        requests.push_back(request);
        Answer answer = respond(request, static_cast<int>(requests.size()) - 1);
        if (!answer.bytes.empty()) scheduled_.push_back({now_s + answer.delay_s, std::move(answer.bytes)});
      }
    }
    for (auto it = scheduled_.begin(); it != scheduled_.end();) {
      if (it->due_s <= now_s) {
        REQUIRE(channel_.send(it->bytes) == it->bytes.size());
        it = scheduled_.erase(it);
      } else {
        ++it;
      }
    }
  }

  void send_now(const Bytes& bytes) { REQUIRE(channel_.send(bytes) == bytes.size()); }

 private:
  struct Scheduled {
    double due_s;
    Bytes bytes;
  };
  ByteChannel& channel_;
  std::vector<Scheduled> scheduled_;
};

struct Timed {
  double time_s;
  Result result;
};

// Ticks of 1 ms from `from_ms` to `to_ms` inclusive: the exchange, then the hand.
std::vector<Timed> run(Exchange& exchange, ByteChannel& host, FakeHand& hand, int from_ms, int to_ms) {
  std::vector<Timed> results;
  for (int ms = from_ms; ms <= to_ms; ++ms) {
    const double now_s = ms * 1e-3;
    if (std::optional<Result> result = exchange.poll(now_s, host)) results.push_back({now_s, *result});
    hand.serve(now_s);
  }
  return results;
}

}  // namespace

TEST_CASE("a binary read goes out as 3 bytes and completes with the reply", "[sdh2][exchange]") {
  MemoryPipe pipe;
  FakeHand hand(pipe.hand());
  hand.respond = [](const ReceivedRequest&, int) { return Answer{kPosReply}; };
  Exchange exchange;
  REQUIRE(exchange.submit(binary_read_request(Command::pos, 7)));
  CHECK_FALSE(exchange.idle());
  const auto results = run(exchange, pipe.host(), hand, 0, 50);
  REQUIRE(results.size() == 1);
  const Result& r = results[0].result;
  CHECK(r.tag == 7);
  CHECK(r.command == Command::pos);
  CHECK(r.outcome == Outcome::completed);
  CHECK(r.attempts == 1);
  CHECK(r.reply.kind == ReplyKind::binary);
  CHECK(r.reply.values[1] == -10.0);
  CHECK(results[0].time_s < 0.01);
  CHECK(hand.raw == kPosRead);
  CHECK(exchange.idle());
  CHECK(exchange.counters().completed == 1);
  CHECK(exchange.counters().timeouts == 0);
}

TEST_CASE("an ASCII write goes out as text and completes with the echo", "[sdh2][exchange]") {
  MemoryPipe pipe;
  FakeHand hand(pipe.hand());
  hand.respond = [](const ReceivedRequest&, int) { return Answer{ascii("P=0,-10,10,-10,10,-10,10\r\n")}; };
  Exchange exchange;
  REQUIRE(exchange.submit(ascii_write_request(Command::p, kWorkedExample, 1)));
  const auto results = run(exchange, pipe.host(), hand, 0, 50);
  REQUIRE(results.size() == 1);
  CHECK(results[0].result.outcome == Outcome::completed);
  CHECK(results[0].result.reply.value_count == 7);
  CHECK(hand.raw == ascii("p=0,-10,10,-10,10,-10,10\r\n"));
}

TEST_CASE("a timeout sends the resync, drains, retries, and the retry succeeds", "[sdh2][exchange]") {
  MemoryPipe pipe;
  FakeHand hand(pipe.hand());
  // The first request is lost; the second is answered.
  hand.respond = [](const ReceivedRequest&, int i) { return i == 0 ? Answer{} : Answer{kPosReply}; };
  Exchange exchange;  // 0.1 s binary timeout, 0.5 s drain
  REQUIRE(exchange.submit(binary_read_request(Command::pos, 3)));

  // Before the timeout only the request is on the wire.
  CHECK(run(exchange, pipe.host(), hand, 0, 90).empty());
  CHECK(hand.raw == kPosRead);
  // Past it the resync follows, and during the drain nothing else.
  CHECK(run(exchange, pipe.host(), hand, 91, 590).empty());
  CHECK(hand.raw == kPosRead + kResync);
  CHECK(hand.parser.counters().empty_lines == 1);  // the hand saw the resync as a blank line
  // After the drain, the retry, and its reply.
  const auto results = run(exchange, pipe.host(), hand, 591, 700);
  CHECK(hand.raw == kPosRead + kResync + kPosRead);
  REQUIRE(results.size() == 1);
  CHECK(results[0].time_s == Approx(0.6).margin(0.005));
  CHECK(results[0].result.outcome == Outcome::completed);
  CHECK(results[0].result.attempts == 2);
  CHECK(results[0].result.tag == 3);
  const ExchangeCounters& c = exchange.counters();
  CHECK(c.timeouts == 1);
  CHECK(c.retries == 1);
  CHECK(c.resyncs == 1);
  CHECK(c.completed == 1);
}

TEST_CASE("with the daemon's 50 ms drain on CAN and TCP two lost replies cost 0.3 s, not 1.2 s", "[sdh2][exchange]") {
  MemoryPipe pipe;
  FakeHand hand(pipe.hand());
  // The first two requests are lost; the third is answered.
  hand.respond = [](const ReceivedRequest&, int i) { return i < 2 ? Answer{} : Answer{kPosReply}; };
  ExchangeConfig config;
  config.drain_s = 0.05;
  Exchange exchange(config);
  REQUIRE(exchange.submit(binary_read_request(Command::pos, 4)));
  const auto results = run(exchange, pipe.host(), hand, 0, 1000);
  REQUIRE(results.size() == 1);
  CHECK(results[0].result.outcome == Outcome::completed);
  CHECK(results[0].result.attempts == 3);
  // Sent at 0, 0.15 and 0.3 s: each lost one its 0.1 s timeout and the drain after it.
  CHECK(results[0].time_s == Approx(0.3).margin(0.005));
  CHECK(hand.raw == kPosRead + kResync + kPosRead + kResync + kPosRead);
}

TEST_CASE("a late reply during the drain is thrown away, not taken for the retry's", "[sdh2][exchange]") {
  MemoryPipe pipe;
  FakeHand hand(pipe.hand());
  // The first answer comes 0.2 s late (timeout 0.1 s); it carries other values than the second.
  hand.respond = [](const ReceivedRequest&, int i) { return i == 0 ? Answer{kNanPosReply, 0.2} : Answer{kPosReply}; };
  Exchange exchange;
  REQUIRE(exchange.submit(binary_read_request(Command::pos, 0)));
  const auto results = run(exchange, pipe.host(), hand, 0, 1000);
  REQUIRE(results.size() == 1);
  CHECK(results[0].result.outcome == Outcome::completed);
  CHECK(results[0].result.attempts == 2);
  CHECK(results[0].result.reply.non_finite_mask == 0);
  CHECK(exchange.counters().bytes_drained == 32);
  CHECK(exchange.counters().unexpected_replies == 0);
  CHECK(exchange.counters().garbled_replies == 0);
}

TEST_CASE("when every attempt times out the request fails with no_reply", "[sdh2][exchange]") {
  MemoryPipe pipe;
  FakeHand hand(pipe.hand());  // silent
  Exchange exchange;
  REQUIRE(exchange.submit(binary_read_request(Command::pos, 9)));
  const auto results = run(exchange, pipe.host(), hand, 0, 1400);
  REQUIRE(results.size() == 1);
  const Result& r = results[0].result;
  CHECK(r.outcome == Outcome::no_reply);
  CHECK(r.attempts == 3);
  CHECK(r.tag == 9);
  // Sent at 0, 0.6 and 1.2 s, each timing out 0.1 s later.
  CHECK(results[0].time_s == Approx(1.3).margin(0.005));
  CHECK(hand.raw == kPosRead + kResync + kPosRead + kResync + kPosRead + kResync);
  const ExchangeCounters& c = exchange.counters();
  CHECK(c.timeouts == 3);
  CHECK(c.retries == 2);
  CHECK(c.resyncs == 3);
  CHECK(c.no_reply_failures == 1);
  CHECK(c.completed == 0);
  CHECK_FALSE(exchange.idle());  // still draining after the failure
}

TEST_CASE("after a failure the next request waits for the drain", "[sdh2][exchange]") {
  MemoryPipe pipe;
  FakeHand hand(pipe.hand());
  hand.respond = [](const ReceivedRequest&, int i) { return i < 3 ? Answer{} : Answer{kStateReply}; };
  Exchange exchange;
  REQUIRE(exchange.submit(binary_read_request(Command::pos, 1)));
  REQUIRE(exchange.submit(binary_read_request(Command::state, 2)));
  const auto results = run(exchange, pipe.host(), hand, 0, 2500);
  REQUIRE(results.size() == 2);
  CHECK(results[0].result.outcome == Outcome::no_reply);
  CHECK(results[1].result.outcome == Outcome::completed);
  CHECK(results[1].result.tag == 2);
  // Failed at 1.3 s, drained until 1.8 s.
  CHECK(results[1].time_s == Approx(1.8).margin(0.005));
  CHECK(exchange.idle());
}

TEST_CASE("an E<n> reply fails the outstanding request once the hand refuses it again", "[sdh2][exchange]") {
  MemoryPipe pipe;
  FakeHand hand(pipe.hand());
  hand.respond = [](const ReceivedRequest&, int) { return Answer{ascii("E24\r\n")}; };
  Exchange exchange;
  REQUIRE(exchange.submit(ascii_write_request(Command::p, kWorkedExample, 5)));
  const auto results = run(exchange, pipe.host(), hand, 0, 1500);
  REQUIRE(results.size() == 1);
  const Result& r = results[0].result;
  CHECK(r.outcome == Outcome::firmware_error);
  CHECK(r.firmware_code == ReturnCode::range_error);
  CHECK(r.reply.kind == ReplyKind::error);
  // No CRC vouches for an E<n> line: asked once more after a resync, and refused again.
  CHECK(r.attempts == 2);
  CHECK(hand.requests.size() == 2);
  CHECK(exchange.counters().firmware_errors == 1);
  CHECK(exchange.counters().refusals_asked_again == 1);
  CHECK(exchange.counters().refusals_not_repeated == 0);
  CHECK(exchange.counters().resyncs == 1);
  CHECK(exchange.counters().retries == 1);
}

TEST_CASE("a refusal the hand does not repeat was damage: the second asking completes the request",
          "[sdh2][exchange]") {
  MemoryPipe pipe;
  FakeHand hand(pipe.hand());
  const Bytes accepted = hex("85 1e 07 00 00000000 000020c1 00002041 000020c1 00002041 000020c1 00002041");
  hand.respond = [&](const ReceivedRequest&, int i) { return Answer{i == 0 ? kRefusedPReply : accepted}; };
  Exchange exchange;
  REQUIRE(exchange.submit(binary_write_request(Command::p, kWorkedExample, 4)));
  const auto results = run(exchange, pipe.host(), hand, 0, 1500);
  REQUIRE(results.size() == 1);
  CHECK(results[0].result.outcome == Outcome::completed);
  CHECK(exchange.counters().firmware_errors == 0);
  CHECK(exchange.counters().refusals_asked_again == 1);
  CHECK(exchange.counters().refusals_not_repeated == 1);
}

TEST_CASE("on RS-232 a binary refusal is final at once: its CRC vouches for it", "[sdh2][exchange]") {
  MemoryPipe pipe;
  FakeHand hand(pipe.hand());
  hand.parser = RequestParser(BinaryCrc::crc16);
  hand.respond = [](const ReceivedRequest& r, int) {
    std::array<std::uint8_t, 64> out{};
    const std::size_t n = encode_binary_response(out, *r.command, ReturnCode::range_error, std::span(r.values).first(7),
                                                 BinaryCrc::crc16);
    return Answer{Bytes(out.begin(), out.begin() + static_cast<long>(n))};
  };
  ExchangeConfig config;
  config.binary_crc = BinaryCrc::crc16;
  Exchange exchange(config);
  REQUIRE(exchange.submit(binary_write_request(Command::p, kWorkedExample, 4)));
  const auto results = run(exchange, pipe.host(), hand, 0, 1500);
  REQUIRE(results.size() == 1);
  CHECK(results[0].result.outcome == Outcome::firmware_error);
  CHECK(results[0].result.attempts == 1);
  CHECK(exchange.counters().refusals_asked_again == 0);
}

TEST_CASE("an E<n> also fails an outstanding binary request", "[sdh2][exchange]") {
  MemoryPipe pipe;
  FakeHand hand(pipe.hand());
  hand.respond = [](const ReceivedRequest&, int) { return Answer{ascii("E13\r\n")}; };
  Exchange exchange;
  REQUIRE(exchange.submit(binary_read_request(Command::tvav, 0)));
  const auto results = run(exchange, pipe.host(), hand, 0, 1500);
  REQUIRE(results.size() == 1);
  CHECK(results[0].result.outcome == Outcome::firmware_error);
  CHECK(results[0].result.firmware_code == ReturnCode::cmd_unknown);
}

TEST_CASE("a binary status other than ok fails the request with that code", "[sdh2][exchange]") {
  MemoryPipe pipe;
  FakeHand hand(pipe.hand());
  hand.respond = [](const ReceivedRequest&, int) { return Answer{kRefusedPReply}; };
  Exchange exchange;
  REQUIRE(exchange.submit(binary_write_request(Command::p, kWorkedExample, 4)));
  const auto results = run(exchange, pipe.host(), hand, 0, 1500);
  REQUIRE(results.size() == 1);
  CHECK(results[0].result.outcome == Outcome::firmware_error);
  CHECK(results[0].result.firmware_code == ReturnCode::range_error);
  CHECK(results[0].result.reply.command == Command::p);
  const Bytes p = hex("85 1d 07 00000000 000020c1 00002041 000020c1 00002041 000020c1 00002041");
  CHECK(hand.raw == concat({p, kResync, p}));
  REQUIRE(hand.requests.size() == 2);  // asked once more: no CRC vouches for the status
  CHECK(hand.requests[0].value_count == 7);
}

TEST_CASE("replies with nothing outstanding, or to another command, are counted and ignored", "[sdh2][exchange]") {
  MemoryPipe pipe;
  FakeHand hand(pipe.hand());
  Exchange exchange;
  hand.send_now(ascii("VLIM=83,140,200,140,200,140,200\r\n"));
  CHECK(run(exchange, pipe.host(), hand, 0, 5).empty());
  CHECK(exchange.counters().unexpected_replies == 1);

  // Wrong name, wrong encoding, then the right reply.
  hand.respond = [](const ReceivedRequest&, int) {
    return Answer{ascii("M=1\r\n") + ascii("POS=0,0,0,0,0,0,0\r\n") + kStateReply + kPosReply};
  };
  REQUIRE(exchange.submit(binary_read_request(Command::pos, 2)));
  const auto results = run(exchange, pipe.host(), hand, 6, 50);
  REQUIRE(results.size() == 1);
  CHECK(results[0].result.outcome == Outcome::completed);
  CHECK(results[0].result.reply.kind == ReplyKind::binary);
  CHECK(exchange.counters().unexpected_replies == 4);
}

TEST_CASE("an ASCII single-axis request matches only the echo of its axis", "[sdh2][exchange]") {
  MemoryPipe pipe;
  FakeHand hand(pipe.hand());
  hand.respond = [](const ReceivedRequest&, int) {
    return Answer{ascii("P=1,2,3,4,5,6,7\r\nP(2)=1\r\nP(3)=12.5\r\n")};
  };
  Exchange exchange;
  REQUIRE(exchange.submit(ascii_axis_write_request(Command::p, 3, 12.5, 0)));
  const auto results = run(exchange, pipe.host(), hand, 0, 50);
  REQUIRE(results.size() == 1);
  CHECK(results[0].result.reply.axis == 3);
  CHECK(results[0].result.reply.values[0] == 12.5);
  CHECK(exchange.counters().unexpected_replies == 2);
  CHECK(hand.raw == ascii("p(3)=12.5\r\n"));
}

TEST_CASE("only one request is outstanding at a time, in submission order", "[sdh2][exchange]") {
  MemoryPipe pipe;
  FakeHand hand(pipe.hand());
  Exchange exchange;
  REQUIRE(exchange.submit(binary_read_request(Command::pos, 1)));
  REQUIRE(exchange.submit(binary_read_request(Command::state, 2)));
  REQUIRE(exchange.submit(ascii_read_request(Command::vlim, 3)));
  CHECK(exchange.queued() == 3);
  CHECK(run(exchange, pipe.host(), hand, 0, 20).empty());
  CHECK(hand.raw == kPosRead);
  CHECK(exchange.queued() == 2);

  hand.send_now(kPosReply);
  auto results = run(exchange, pipe.host(), hand, 21, 40);
  REQUIRE(results.size() == 1);
  CHECK(results[0].result.tag == 1);
  CHECK(hand.raw == kPosRead + hex("84 01 00"));

  hand.send_now(kStateReply);
  results = run(exchange, pipe.host(), hand, 41, 60);
  REQUIRE(results.size() == 1);
  CHECK(results[0].result.tag == 2);
  CHECK(hand.raw == kPosRead + hex("84 01 00") + ascii("vlim\r\n"));

  hand.send_now(ascii("VLIM=83,140,200,140,200,140,200\r\n"));
  results = run(exchange, pipe.host(), hand, 61, 80);
  REQUIRE(results.size() == 1);
  CHECK(results[0].result.tag == 3);
  CHECK(results[0].result.reply.values[0] == 83.0);
  CHECK(exchange.idle());
}

TEST_CASE("a garbled binary reply is ignored and the request retried", "[sdh2][exchange]") {
  MemoryPipe pipe;
  FakeHand hand(pipe.hand());
  hand.respond = [](const ReceivedRequest&, int i) { return Answer{i == 0 ? kNanPosReply : kPosReply}; };
  Exchange exchange;
  REQUIRE(exchange.submit(binary_read_request(Command::pos, 0)));
  const auto results = run(exchange, pipe.host(), hand, 0, 1000);
  REQUIRE(results.size() == 1);
  CHECK(results[0].result.outcome == Outcome::completed);
  CHECK(results[0].result.attempts == 2);
  CHECK(results[0].result.reply.non_finite_mask == 0);
  CHECK(exchange.counters().garbled_replies == 1);
}

TEST_CASE("a reply cut short is discarded at the timeout and the retry succeeds", "[sdh2][exchange]") {
  MemoryPipe pipe;
  FakeHand hand(pipe.hand());
  hand.respond = [](const ReceivedRequest&, int i) {
    return i == 0 ? Answer{Bytes(kPosReply.begin(), kPosReply.begin() + 20)} : Answer{kStateReply};
  };
  Exchange exchange;
  REQUIRE(exchange.submit(binary_read_request(Command::state, 0)));
  const auto results = run(exchange, pipe.host(), hand, 0, 1000);
  REQUIRE(results.size() == 1);
  CHECK(results[0].result.outcome == Outcome::completed);
  CHECK(results[0].result.attempts == 2);
  CHECK(results[0].result.reply.values[5] == 6.0);
  CHECK(exchange.parser_counters().frames.discarded_partials == 1);
}

TEST_CASE("the queue is bounded and requests that could not be encoded are refused", "[sdh2][exchange]") {
  Exchange exchange;
  for (std::size_t i = 0; i < Exchange::kQueueCapacity; ++i)
    REQUIRE(exchange.submit(binary_read_request(Command::pos, static_cast<std::uint32_t>(i))));
  CHECK_FALSE(exchange.submit(binary_read_request(Command::pos, 99)));
  CHECK(exchange.queued() == Exchange::kQueueCapacity);

  Exchange other;
  std::array<double, 7> values = kWorkedExample;
  values[2] = std::nan("");
  const Request nan_request = binary_write_request(Command::p, values, 1);
  CHECK(nan_request.size == 0);
  CHECK_FALSE(other.submit(nan_request));
  CHECK_FALSE(other.submit(ascii_axis_read_request(Command::p, 7, 1)));
  CHECK(other.counters().rejected == 2);
  CHECK(other.idle());
}

TEST_CASE("request factories fill in the encoded bytes and how to match the reply", "[sdh2][exchange]") {
  const Request r = ascii_axis_read_request(Command::pos, 4, 11);
  CHECK(r.tag == 11);
  CHECK(r.command == Command::pos);
  CHECK(r.encoding == Encoding::ascii);
  CHECK(r.axis == 4);
  REQUIRE(r.size == 8);
  CHECK(std::memcmp(r.bytes.data(), "pos(4)\r\n", 8) == 0);
  const Request b = binary_read_request(Command::vel, 0);
  CHECK(b.encoding == Encoding::binary);
  CHECK(b.axis == kAllAxes);
  CHECK(Bytes(b.bytes.begin(), b.bytes.begin() + b.size) == hex("81 01 00"));
  const Request w = ascii_read_request(Command::ver, 0);
  CHECK(Bytes(w.bytes.begin(), w.bytes.begin() + w.size) == ascii("ver\r\n"));
}

TEST_CASE("a requested resync goes first and drains stale input before the next request", "[sdh2][exchange]") {
  MemoryPipe pipe;
  FakeHand hand(pipe.hand());
  // A crashed client's leftovers on the line, answered before we ever asked.
  hand.send_now(ascii("VLIM=83,140,200,140,200,140,200\r\n") + kPosReply);
  hand.respond = [](const ReceivedRequest&, int) { return Answer{ascii("VER=0.0.3.1\r\n")}; };
  ExchangeConfig config;
  config.drain_s = 0.1;  // the library's connect drain
  Exchange exchange(config);
  exchange.request_resync();
  CHECK_FALSE(exchange.idle());
  REQUIRE(exchange.submit(ascii_read_request(Command::ver, 0)));
  CHECK(run(exchange, pipe.host(), hand, 0, 95).empty());
  CHECK(hand.raw == kResync);
  const auto results = run(exchange, pipe.host(), hand, 96, 200);
  REQUIRE(results.size() == 1);
  CHECK(results[0].time_s == Approx(0.1).margin(0.005));
  CHECK(results[0].result.reply.text_view() == "0.0.3.1");
  CHECK(hand.raw == kResync + ascii("ver\r\n"));
  CHECK(exchange.counters().bytes_drained == 33 + 32);
  CHECK(exchange.counters().unexpected_replies == 0);
}

TEST_CASE("a request's own timeout overrides the configured one", "[sdh2][exchange]") {
  for (const double timeout_s : {0.0, 2.0}) {
    MemoryPipe pipe;
    FakeHand hand(pipe.hand());
    hand.respond = [](const ReceivedRequest&, int) { return Answer{ascii("VER=0.0.3.1\r\n"), 1.5}; };
    Exchange exchange;  // ASCII: 1 s
    Request ver = ascii_read_request(Command::ver, 0);
    ver.timeout_s = timeout_s;
    REQUIRE(exchange.submit(ver));
    const auto results = run(exchange, pipe.host(), hand, 0, 4000);
    INFO("timeout " << timeout_s);
    REQUIRE_FALSE(results.empty());
    CHECK(results[0].result.outcome == Outcome::completed);
    // With the default the 1.5 s answer is too late: retried after a drain.
    CHECK(results[0].result.attempts == (timeout_s == 0.0 ? 2 : 1));
  }
}

namespace {
// Takes at most one byte per send, as a congested transport might.
class TrickleChannel final : public ByteChannel {
 public:
  explicit TrickleChannel(ByteChannel& inner) : inner_(inner) {}
  std::size_t receive(std::span<std::uint8_t> out) override { return inner_.receive(out); }
  std::size_t send(std::span<const std::uint8_t> bytes) override {
    return inner_.send(bytes.first(std::min<std::size_t>(bytes.size(), 1)));
  }
  void service() override {}
  bool connected() const override { return true; }

 private:
  ByteChannel& inner_;
};
}  // namespace

TEST_CASE("a request the channel takes a byte at a time still goes out whole", "[sdh2][exchange]") {
  MemoryPipe pipe;
  TrickleChannel host(pipe.host());
  FakeHand hand(pipe.hand());
  Exchange exchange;
  REQUIRE(exchange.submit(ascii_read_request(Command::p_min, 0)));
  CHECK(run(exchange, host, hand, 0, 1).empty());
  CHECK(hand.raw == ascii("p_m"));  // one byte per flush: queued at the end of tick 0, two flushes in tick 1
  // A reply arriving before the request is all on the wire cannot be its reply.
  hand.send_now(ascii("P_MIN=0,0,0,0,0,0,0\r\n"));
  CHECK(run(exchange, host, hand, 2, 2).empty());
  CHECK(exchange.counters().unexpected_replies == 1);
  hand.respond = [](const ReceivedRequest&, int) {
    return Answer{ascii("P_MIN=0.0,-90.0,-90.0,-90.0,-90.0,-90.0,-90.0\r\n")};
  };
  const auto results = run(exchange, host, hand, 3, 50);
  REQUIRE(results.size() == 1);
  CHECK(results[0].result.reply.values[1] == -90.0);
  CHECK(hand.raw == ascii("p_min\r\n"));
}

TEST_CASE("exchange configurations are checked field by field", "[sdh2][exchange]") {
  CHECK(first_config_error(ExchangeConfig{}) == nullptr);
  ExchangeConfig c;
  c.binary_timeout_s = 0.0;
  CHECK(std::string(first_config_error(c)).find("binary_timeout_s") != std::string::npos);
  c = {};
  c.ascii_timeout_s = std::nan("");
  CHECK(std::string(first_config_error(c)).find("ascii_timeout_s") != std::string::npos);
  c = {};
  c.max_attempts = 0;
  CHECK(std::string(first_config_error(c)).find("max_attempts") != std::string::npos);
  c = {};
  c.drain_s = -1.0;
  CHECK(std::string(first_config_error(c)).find("drain_s") != std::string::npos);
  CHECK(std::string(to_string(Outcome::no_reply)) == "no_reply");
}

TEST_CASE("max_attempts 1 fails at the first timeout", "[sdh2][exchange]") {
  MemoryPipe pipe;
  FakeHand hand(pipe.hand());
  ExchangeConfig config;
  config.max_attempts = 1;
  Exchange exchange(config);
  REQUIRE(exchange.submit(binary_read_request(Command::pos, 0)));
  const auto results = run(exchange, pipe.host(), hand, 0, 200);
  REQUIRE(results.size() == 1);
  CHECK(results[0].result.outcome == Outcome::no_reply);
  CHECK(results[0].result.attempts == 1);
  CHECK(results[0].time_s == Approx(0.1).margin(0.005));
  CHECK(exchange.counters().retries == 0);
}

TEST_CASE("on RS-232 binary requests go out with their CRC and replies with a good one complete",
          "[sdh2][exchange][crc]") {
  MemoryPipe pipe;
  FakeHand hand(pipe.hand());
  hand.parser = RequestParser(BinaryCrc::crc16);
  hand.respond = [](const ReceivedRequest& r, int) {
    std::array<std::uint8_t, 64> out{};
    const std::size_t n =
        encode_binary_response(out, *r.command, ReturnCode::ok, std::span(r.values).first(7), BinaryCrc::crc16);
    return Answer{Bytes(out.begin(), out.begin() + static_cast<long>(n))};
  };
  ExchangeConfig config;
  config.binary_crc = BinaryCrc::crc16;
  Exchange exchange(config);
  REQUIRE(exchange.submit(binary_read_request(Command::pos, 1)));
  REQUIRE(exchange.submit(binary_write_request(Command::p, kWorkedExample, 2)));
  // ASCII is the same on every link.
  REQUIRE(exchange.submit(ascii_read_request(Command::ver, 3)));
  hand.respond = [inner = hand.respond](const ReceivedRequest& r, int i) {
    return r.encoding == Encoding::ascii ? Answer{ascii("VER=0.0.3.1\r\n")} : inner(r, i);
  };
  const auto results = run(exchange, pipe.host(), hand, 0, 100);
  REQUIRE(results.size() == 3);
  for (const Timed& t : results) CHECK(t.result.outcome == Outcome::completed);
  CHECK(results[1].result.reply.values[1] == -10.0);
  CHECK(hand.raw == concat({hex("83 03 00 dc 1e"),
                            hex("85 1f 07 00000000 000020c1 00002041 000020c1 00002041 000020c1 00002041 c5 00"),
                            ascii("ver\r\n")}));
  CHECK(hand.parser.counters().crc_errors == 0);
}

TEST_CASE("on RS-232 a reply with a bad CRC is dropped and the request sent again", "[sdh2][exchange][crc]") {
  MemoryPipe pipe;
  FakeHand hand(pipe.hand());
  hand.parser = RequestParser(BinaryCrc::crc16);
  // The first reply's angle 1 damaged on the line (the CRC no longer matches), the second whole.
  const Bytes good = hex("83 20 07 00 00000000 000020c1 00002041 000020c1 00002041 000020c1 00002041 4e 5a");
  Bytes bad = good;
  bad[8] ^= 0x04;
  hand.respond = [&](const ReceivedRequest&, int i) { return Answer{i == 0 ? bad : good}; };
  ExchangeConfig config;
  config.binary_crc = BinaryCrc::crc16;
  Exchange exchange(config);
  REQUIRE(exchange.submit(binary_read_request(Command::pos, 0)));
  const auto results = run(exchange, pipe.host(), hand, 0, 1000);
  REQUIRE(results.size() == 1);
  CHECK(results[0].result.outcome == Outcome::completed);
  CHECK(results[0].result.attempts == 2);
  CHECK(results[0].result.reply.values[1] == -10.0);
  CHECK(exchange.parser_counters().crc_errors == 1);
  CHECK(exchange.counters().timeouts == 1);
  CHECK(exchange.counters().completed == 1);
}

TEST_CASE("on RS-232 the hand's crc_error is a damaged request, sent again at once after the resync",
          "[sdh2][exchange][crc]") {
  MemoryPipe pipe;
  FakeHand hand(pipe.hand());
  hand.parser = RequestParser(BinaryCrc::crc16);
  const Bytes good = hex("83 20 07 00 00000000 000020c1 00002041 000020c1 00002041 000020c1 00002041 4e 5a");
  std::array<std::uint8_t, 64> out{};
  const std::size_t n = encode_binary_response(out, Command::pos, ReturnCode::crc_error, {}, BinaryCrc::crc16);
  const Bytes refusal(out.begin(), out.begin() + static_cast<long>(n));
  hand.respond = [&](const ReceivedRequest&, int i) { return Answer{i == 0 ? refusal : good}; };
  ExchangeConfig config;
  config.binary_crc = BinaryCrc::crc16;
  Exchange exchange(config);
  REQUIRE(exchange.submit(binary_read_request(Command::pos, 0)));
  const auto results = run(exchange, pipe.host(), hand, 0, 1000);
  REQUIRE(results.size() == 1);
  CHECK(results[0].result.outcome == Outcome::completed);
  CHECK(results[0].result.attempts == 2);
  // The retry came after the drain from the refusal, not after a timeout on top of it.
  CHECK(results[0].time_s < 0.55);
  CHECK(exchange.counters().crc_refusals == 1);
  CHECK(exchange.counters().timeouts == 0);
  CHECK(exchange.counters().firmware_errors == 0);
}

TEST_CASE("on RS-232 a request damaged every time fails with no_reply after its attempts", "[sdh2][exchange][crc]") {
  MemoryPipe pipe;
  FakeHand hand(pipe.hand());
  hand.parser = RequestParser(BinaryCrc::crc16);
  hand.respond = [](const ReceivedRequest&, int) { return Answer{ascii("E33\r\n")}; };
  ExchangeConfig config;
  config.binary_crc = BinaryCrc::crc16;
  Exchange exchange(config);
  REQUIRE(exchange.submit(binary_read_request(Command::pos, 0)));
  const auto results = run(exchange, pipe.host(), hand, 0, 3000);
  REQUIRE(results.size() == 1);
  CHECK(results[0].result.outcome == Outcome::no_reply);
  CHECK(results[0].result.attempts == 3);
  CHECK(exchange.counters().crc_refusals == 3);
}
