// SPDX-License-Identifier: Apache-2.0
// sdh-sim live on TCP loopback with --truth-socket: a reader gets well-formed JSON lines with a
// growing time, and sees the object released into a grasp the daemon's own SDH2 exchange
// commands, then dropped when the fingers open; a reader that never reads loses lines without
// costing the other reader any.
#include "sdh/link/sdh2_exchange.hpp"
#include "sdh/link/tcp_channel.hpp"

#include "live_sim.hpp"
#include "sim_rig.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <optional>
#include <thread>
#include <vector>

using Catch::Detail::Approx;
using sdh::link::TcpByteChannel;
using sim_test::clock_s;
using sim_test::LiveSim;
using Json = nlohmann::json;

namespace {

/// A reader of the truth socket: connects once, then collects the lines that have arrived,
/// parsed; a line that is not a JSON object is kept as text and counted.
class TruthReader {
 public:
  explicit TruthReader(const std::string& path) {
    fd_ = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    sockaddr_un address{};
    address.sun_family = AF_UNIX;
    std::memcpy(address.sun_path, path.c_str(), path.size() + 1);
    connected_ = ::connect(fd_, reinterpret_cast<const sockaddr*>(&address), sizeof address) == 0;
  }
  ~TruthReader() { ::close(fd_); }
  TruthReader(const TruthReader&) = delete;
  TruthReader& operator=(const TruthReader&) = delete;

  bool connected() const { return connected_; }

  /// Takes what has arrived; false once the far end has closed.
  bool read() {
    char buf[65536];
    for (;;) {
      const ssize_t n = ::recv(fd_, buf, sizeof buf, MSG_DONTWAIT);
      if (n == 0) return false;
      if (n < 0) return true;
      pending_.append(buf, static_cast<std::size_t>(n));
      for (std::size_t end; (end = pending_.find('\n')) != std::string::npos; pending_.erase(0, end + 1)) {
        const std::string line = pending_.substr(0, end);
        Json parsed = Json::parse(line, nullptr, false);
        if (parsed.is_object()) {
          lines_.push_back(std::move(parsed));
        } else {
          malformed_.push_back(line);
        }
      }
    }
  }

  const std::vector<Json>& lines() const { return lines_; }
  const std::vector<std::string>& malformed() const { return malformed_; }
  /// Bytes after the last line end: part of a line.
  std::size_t partial_bytes() const { return pending_.size(); }

 private:
  int fd_ = -1;
  bool connected_ = false;
  std::string pending_;
  std::vector<Json> lines_;
  std::vector<std::string> malformed_;
};

/// The first line's index for which `pred` holds, or none.
template <class Pred>
std::optional<std::size_t> first_line(const std::vector<Json>& lines, Pred pred) {
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (pred(lines[i])) return i;
  }
  return std::nullopt;
}

/// Every truth line has the keys truth_json_line() writes, with the types it writes.
void check_shape(const Json& line) {
  INFO(line.dump());
  REQUIRE(line.at("t_s").is_number());
  CHECK(line.at("x_mm").is_number());
  CHECK(line.at("z_mm").is_number());
  CHECK(line.at("angle_rad").is_number());
  CHECK(line.at("released").is_boolean());
  CHECK(line.at("dropped").is_boolean());
  CHECK(line.at("dropped_at_s").is_number());
  REQUIRE(line.at("pads").is_array());
  REQUIRE(line.at("pads").size() == 4);
  for (const Json& pad : line.at("pads")) {
    CHECK(pad.at("contact").is_boolean());
    CHECK(pad.at("normal_n").is_number());
  }
}

/// The number in the stop report after `label`, e.g. "lines sent" in "..., 150 lines sent, ...".
unsigned long long reported(const std::string& output, const std::string& label) {
  const std::size_t at = output.find(" " + label);
  if (at == std::string::npos) return ~0ull;
  std::size_t start = output.rfind(' ', at - 1);
  return std::strtoull(output.c_str() + start + 1, nullptr, 10);
}

std::array<double, 7> to_deg(const std::array<double, sdh::sim::kAxes>& rad) {
  std::array<double, 7> deg{};
  for (std::size_t a = 0; a < deg.size(); ++a) deg[a] = sdh::rad_to_deg(rad[a]);
  return deg;
}

}  // namespace

TEST_CASE("sdh-sim truth socket: JSON lines with a growing time, the release and the drop") {
  LiveSim sim;
  const std::string socket_path = sim.dir() + "/truth.sock";
  REQUIRE(sim.start(SDH_SIM_BINARY, {"--scenario", SDH_SIM_SCENARIO_DIR "/wood_block.toml", "--tcp", "--sdh2-port", "0",
                                     "--tactile-port", "0", "--truth-socket", socket_path, "--seconds", "60"}));
  const LiveSim::Ports ports = sim.wait_for_tcp_ports(20.0);
  INFO(sim.output());
  REQUIRE(ports.sdh2 != 0);
  // The socket listens before the start-up line is printed.
  TruthReader truth(socket_path);
  REQUIRE(truth.connected());

  TcpByteChannel::Opened opened = TcpByteChannel::resolve("127.0.0.1", ports.sdh2, {});
  REQUIRE(opened.channel);
  TcpByteChannel& sdh2 = *opened.channel;
  sdh::sdh2::Exchange exchange;
  exchange.request_resync();
  std::optional<sdh::sdh2::Result> result;
  // One millisecond of the session: the SDH2 link and the truth socket.
  const auto tick = [&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    sdh2.service();
    if (auto r = exchange.poll(clock_s(), sdh2)) result = r;
    sdh2.service();
    truth.read();
  };
  const auto run_until = [&](double timeout_s, const std::function<bool()>& done) {
    for (const double end_s = clock_s() + timeout_s; clock_s() < end_s;) {
      tick();
      if (done()) return true;
    }
    return false;
  };
  // `p` with the targets, then `m`, each answered.
  const auto move_to = [&](const std::array<double, 7>& targets_deg) {
    using namespace sdh::sdh2;
    const std::array<Request, 2> requests{binary_write_request(Command::p, targets_deg, 1),
                                          binary_read_request(Command::m, 2)};
    for (const Request& request : requests) {
      result.reset();
      REQUIRE(exchange.submit(request));
      REQUIRE(run_until(10.0, [&] { return result.has_value(); }));
      REQUIRE(result->outcome == Outcome::completed);
    }
  };
  const auto is_true = [](const char* key) { return [key](const Json& line) { return line.at(key) == true; }; };

  const sdh::sim::Scenario scenario = sdh::sim::test::shipped("wood_block");
  move_to(to_deg(sdh::sim::test::flat_pinch(sdh::HandGeometry{}, scenario.object, 0.8)));
  REQUIRE(run_until(10.0, [&] { return first_line(truth.lines(), is_true("released")).has_value(); }));
  // Held for half a second of physics once the pinch has closed on it...
  const double released_s = truth.lines()[*first_line(truth.lines(), is_true("released"))].at("t_s").get<double>();
  REQUIRE(run_until(10.0, [&] { return truth.lines().back().at("t_s").get<double>() > released_s + 0.5; }));
  CHECK(truth.lines().back().at("dropped") == false);
  // ...then the fingers open again, as at power-on, and the object falls.
  move_to({90, -15, 25, 0, 0, -15, 25});
  REQUIRE(run_until(10.0, [&] { return first_line(truth.lines(), is_true("dropped")).has_value(); }));

  const std::vector<Json>& lines = truth.lines();
  CHECK(truth.malformed().empty());
  REQUIRE(lines.size() >= 10);
  for (const Json& line : lines) check_shape(line);
  // 50 Hz: every line 20 ms of physics after the one before, none lost for a reader that reads.
  for (std::size_t i = 1; i < lines.size(); ++i) {
    INFO("line " << i << ": " << lines[i].dump());
    CHECK(lines[i].at("t_s").get<double>() - lines[i - 1].at("t_s").get<double>() == Approx(0.02).margin(0.0015));
  }
  const std::size_t released = *first_line(lines, is_true("released"));
  const std::size_t dropped = *first_line(lines, is_true("dropped"));
  CHECK(released > 0);  // open at first, held by the hand-over fixture
  CHECK(dropped > released);
  const double dropped_at_s = lines[dropped].at("dropped_at_s").get<double>();
  CHECK(dropped_at_s > lines[released].at("t_s").get<double>());
  CHECK(dropped_at_s <= lines[dropped].at("t_s").get<double>());
  CHECK(lines[dropped - 1].at("dropped") == false);
  CHECK(lines[dropped - 1].at("dropped_at_s").get<double>() < 0.0);

  REQUIRE(sim.stop(10.0) == 0);
  const std::string report = sim.wait_for_line("sdh-sim: truth socket: ", 1.0);
  INFO(report);
  CHECK(reported(report, "readers") == 1);
  CHECK(reported(report, "dropped") == 0);
  CHECK(reported(sim.wait_for_line("sdh-sim: truth: ", 1.0), "samples lost") == 0);
}

TEST_CASE("sdh-sim truth socket: a reader that never reads loses whole lines, the other one keeps up") {
  LiveSim sim;
  const std::string socket_path = sim.dir() + "/truth.sock";
  // At the highest rate a stuck reader's socket buffer fills within a second.
  REQUIRE(sim.start(SDH_SIM_BINARY,
                    {"--scenario", SDH_SIM_SCENARIO_DIR "/wood_block.toml", "--tcp", "--sdh2-port", "0",
                     "--tactile-port", "0", "--truth-socket", socket_path, "--truth-rate", "1000", "--seconds", "60"}));
  REQUIRE(sim.wait_for_tcp_ports(20.0).sdh2 != 0);
  INFO(sim.output());
  TruthReader stuck(socket_path);
  TruthReader reading(socket_path);
  REQUIRE(stuck.connected());
  REQUIRE(reading.connected());

  // Until the reading one has seen 3 s of physics go by: far more than the stuck one can hold.
  const auto span_s = [&] {
    const auto& lines = reading.lines();
    return lines.empty() ? 0.0 : lines.back().at("t_s").get<double>() - lines.front().at("t_s").get<double>();
  };
  for (const double end_s = clock_s() + 30.0; clock_s() < end_s && span_s() < 3.0;) {
    reading.read();
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  CHECK(span_s() >= 3.0);
  REQUIRE(sim.stop(10.0) == 0);
  const std::string report = sim.wait_for_line("sdh-sim: truth socket: ", 1.0);
  INFO(report);
  CHECK(reported(report, "readers") == 2);
  CHECK(reported(report, "dropped") > 0);

  // Both read to the end (the program has closed them): whole JSON lines only, times growing.
  while (reading.read()) {
  }
  while (stuck.read()) {
  }
  for (const TruthReader* reader : {&reading, &stuck}) {
    CHECK(reader->malformed().empty());
    CHECK(reader->partial_bytes() == 0);
    const std::vector<Json>& lines = reader->lines();
    REQUIRE_FALSE(lines.empty());
    for (std::size_t i = 1; i < lines.size(); ++i) {
      REQUIRE(lines[i].at("t_s").get<double>() > lines[i - 1].at("t_s").get<double>());
    }
  }
  CHECK(stuck.lines().size() < reading.lines().size() / 2);
}
