// SPDX-License-Identifier: Apache-2.0
// Schunk's SDHLibrary-CPP, as the emulator must answer it, without the library: transcripts of
// its demo programs run against sdh-sim over TCP (recorded once by scripts/sdhlibrary-demos
// --record; format in tools/sdhlibrary/transcript-proxy) are replayed here in lockstep, request
// by request at the times the library sent them, against the servers over the real physics.
// Each reply must match the recorded one: exactly, or for measurements (angles, velocities,
// states, temperatures, move durations) in name, status and number of values. Then what the
// programs did to the hand: each program that moves it moves it, the second one after a close
// that powered the axes off included, and the velocity controller runs an axis back and forth.
#include "sdh/link/dsacon_frame.hpp"
#include "sdh/link/dsacon_packet.hpp"
#include "sdh/link/memory_channel.hpp"
#include "sdh/sim/dsacon_server.hpp"
#include "sdh/sim/sdh2_server.hpp"
#include "sdh/sim/simulator_joint_plant.hpp"
#include "sdh/sim/simulator_tactile_plant.hpp"

#include "sim_rig.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

using namespace sdh::sim;
using sdh::link::MemoryPipe;

namespace {

constexpr double kTick_s = 0.001;
/// The recording's clock started this long after the emulator (the script's wait for it).
constexpr double kStartOffset_s = 2.0;
/// A reply later than the recording's next request is waited for this long at most.
constexpr double kReplyPatience_s = 15.0;

struct Request {
  double t_s = 0.0;
  std::string text;  ///< as in the transcript, after "> "
  std::vector<std::string> replies;
};

struct Session {
  int number = 0;
  std::string label;
  std::vector<Request> requests;
};

std::vector<Session> read_transcript(const std::string& name) {
  std::ifstream in(std::string(SDH_SIM_TRANSCRIPT_DIR) + "/" + name);
  REQUIRE(in);
  std::vector<Session> sessions;
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("= session ", 0) == 0) {
      Session s;
      std::istringstream words(line.substr(10));
      words >> s.number;
      std::getline(words >> std::ws, s.label);
      sessions.push_back(s);
    } else if (line.rfind("< ", 0) == 0) {
      REQUIRE(!sessions.empty());
      REQUIRE(!sessions.back().requests.empty());
      sessions.back().requests.back().replies.push_back(line.substr(2));
    } else if (!line.empty() && line[0] != '#') {
      REQUIRE(!sessions.empty());
      const std::size_t mark = line.find(" >");
      REQUIRE(mark != std::string::npos);
      Request r;
      r.t_s = std::stod(line.substr(0, mark));
      r.text = mark + 3 <= line.size() ? line.substr(mark + 3) : "";
      sessions.back().requests.push_back(r);
    }
  }
  return sessions;
}

std::vector<std::uint8_t> from_hex(const std::string& text) {
  std::vector<std::uint8_t> bytes;
  std::istringstream in(text);
  std::string byte;
  while (in >> byte) bytes.push_back(static_cast<std::uint8_t>(std::stoul(byte, nullptr, 16)));
  return bytes;
}

/// A float as the transcript writes it: 2 decimals, trailing zeros dropped.
std::string number(double value) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", value);
  std::string s = buf;
  while (!s.empty() && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  if (s == "-0" || s.empty()) s = "0";
  return s;
}

/// The hand's end of a TCP port: a program connected to it, or none between two programs (the
/// servers then send nothing, as sdh-sim's TcpListenChannel).
class Port final : public sdh::link::ByteChannel {
 public:
  explicit Port(sdh::link::ByteChannel& inner) : inner_(inner) {}
  std::size_t receive(std::span<std::uint8_t> bytes) override { return connected_ ? inner_.receive(bytes) : 0; }
  std::size_t send(std::span<const std::uint8_t> bytes) override { return connected_ ? inner_.send(bytes) : 0; }
  void service() override {}
  bool connected() const override { return connected_; }
  void set_connected(bool connected) { connected_ = connected; }

 private:
  sdh::link::ByteChannel& inner_;
  bool connected_ = false;
};

/// The physics, both plants and both servers, the host's ends on MemoryPipes, on one clock.
struct Rig {
  Rig()
      : simulator(test::shipped("wood_block")),
        joints(simulator),
        tactile(simulator, SimConfig{}.tactile.frame_rate_hz),
        sdh2_server(joints),
        dsacon_server(tactile, booted_in_1_s()) {}

  static DsaconServerConfig booted_in_1_s() {
    DsaconServerConfig config;
    config.boot_delay_s = 1.0;  // as scripts/sdhlibrary-demos starts sdh-sim
    return config;
  }

  void tick() {
    now_s += kTick_s;
    simulator.step(kTick_s);
    sdh2_server.poll(now_s, sdh2_port);
    dsacon_server.poll(now_s, tactile_port);
    for (int a = 0; a < kAxes; ++a) {
      travel_deg[static_cast<std::size_t>(a)] +=
          sdh::rad_to_deg(std::abs(simulator.controller().reference_rad(a) - last_rad[static_cast<std::size_t>(a)]));
      last_rad[static_cast<std::size_t>(a)] = simulator.controller().reference_rad(a);
    }
  }

  Simulator simulator;
  SimulatorJointPlant joints;
  SimulatorTactilePlant tactile;
  Sdh2Server sdh2_server;
  DsaconServer dsacon_server;
  MemoryPipe sdh2_pipe;
  MemoryPipe tactile_pipe;
  Port sdh2_port{sdh2_pipe.hand()};
  Port tactile_port{tactile_pipe.hand()};
  double now_s = 0.0;
  std::array<double, kAxes> last_rad{};
  std::array<double, kAxes> travel_deg{};  ///< each axis' reference travel since the start
};

/// The hand's SDH2 replies, cut as the transcript cuts them.
class Sdh2Replies {
 public:
  void feed(sdh::link::ByteChannel& host) {
    std::array<std::uint8_t, 512> chunk{};
    while (const std::size_t n = host.receive(chunk)) buffer_.insert(buffer_.end(), chunk.begin(), chunk.begin() + n);
    for (;;) {
      if (buffer_.empty()) return;
      if (buffer_[0] >= 0x80) {
        if (buffer_.size() < 2 || buffer_.size() < 2u + buffer_[1]) return;
        const std::size_t size = 2u + buffer_[1];
        std::string text;
        char head[16];
        std::snprintf(head, sizeof head, "#%02x %u", buffer_[0], buffer_[3]);
        text = head;
        for (std::size_t i = 0; i < 7 && 4 + 4 * i + 4 <= size; ++i) {
          float v = 0.0f;
          std::memcpy(&v, &buffer_[4 + 4 * i], sizeof v);
          text += " " + number(v);
        }
        replies_.push_back(text);
        buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(size));
        continue;
      }
      const auto end = std::find(buffer_.begin(), buffer_.end(), '\n');
      if (end == buffer_.end()) return;
      std::string line(buffer_.begin(), end);
      while (!line.empty() && line.back() == '\r') line.pop_back();
      buffer_.erase(buffer_.begin(), end + 1);
      replies_.push_back(line);
    }
  }
  std::vector<std::string> take() { return std::exchange(replies_, {}); }
  std::size_t count() const { return replies_.size(); }

 private:
  std::vector<std::uint8_t> buffer_;
  std::vector<std::string> replies_;
};

/// The name (or binary code) and the values of a reply: "POS" and {…}, "#83 0" and {…}.
struct Shape {
  std::string name;
  std::vector<std::string> values;
};

Shape shape(const std::string& reply) {
  Shape s;
  if (!reply.empty() && reply[0] == '#') {
    std::istringstream in(reply);
    std::string code;
    std::string status;
    in >> code >> status;
    s.name = code + " " + status;
    std::string v;
    while (in >> v) s.values.push_back(v);
    return s;
  }
  const std::size_t eq = reply.find('=');
  s.name = reply.substr(0, eq);
  if (eq == std::string::npos) return s;
  std::istringstream in(reply.substr(eq + 1));
  std::string v;
  while (std::getline(in, v, ',')) s.values.push_back(v);
  return s;
}

/// Replies whose values depend on the physics and the clock, not only on what was asked:
/// measurements, and durations of moves that start from where the hand is.
bool measured(const Shape& s) {
  std::string name = s.name.substr(0, s.name.find('('));
  static const char* const kMeasured[] = {"POS", "VEL", "RVEL", "STATE", "TEMP", "M", "GET_DURATION", "SELGRIP", "GRIP",
                                          "TPAP", "TVAV",
                                          // binary: vel, rvel, pos, state, tpap, tvav
                                          "#81 0", "#82 0", "#83 0", "#84 0", "#8b 0", "#8c 0"};
  return std::any_of(std::begin(kMeasured), std::end(kMeasured), [&](const char* m) { return name == m; });
}

std::vector<std::uint8_t> sdh2_request_bytes(const std::string& text) {
  if (!text.empty() && text[0] == '#') return from_hex(text.substr(1));
  const std::string line = (text.empty() ? std::string(" ") : text) + "\r\n";
  return {line.begin(), line.end()};
}

/// What one replayed SDH2 session did.
struct SessionOutcome {
  double travel_deg = 0.0;
  std::vector<double> axis2_deg;  ///< axis 2's angle in every `pos` the session read
  bool disabled_before_first_move = false;
  bool enabled_after_first_move = false;
};

void sends(sdh::link::ByteChannel& host, const std::vector<std::uint8_t>& bytes) {
  REQUIRE(host.send(bytes) == bytes.size());
}

SessionOutcome replay_sdh2_session(Rig& rig, const Session& session, double& shift_s) {
  SessionOutcome outcome;
  Sdh2Replies replies;
  const std::array<double, kAxes> travel_before = rig.travel_deg;
  bool moved_once = false;
  for (std::size_t k = 0; k < session.requests.size(); ++k) {
    const Request& request = session.requests[k];
    CAPTURE(session.number, session.label, k, request.text);
    while (rig.now_s < request.t_s + kStartOffset_s + shift_s) rig.tick();
    rig.sdh2_port.set_connected(true);
    // The first request that moves the hand: `m`, or a grasp's selgrip or grip.
    const bool first_move = !moved_once && (request.text == "m" || request.text.rfind("selgrip=", 0) == 0 ||
                                            request.text.rfind("grip=", 0) == 0);
    if (first_move) {
      const AxisStates states = rig.joints.axis_states();
      outcome.disabled_before_first_move =
          std::all_of(states.begin(), states.end(), [](auto s) { return s == sdh::sdh2::AxisState::disabled; });
    }
    sends(rig.sdh2_pipe.host(), sdh2_request_bytes(request.text));
    // Until the recording's next request, and past it while a reply is still to come.
    const double next_s =
        k + 1 < session.requests.size() ? session.requests[k + 1].t_s + kStartOffset_s + shift_s : rig.now_s + 0.05;
    const double give_up_s = std::max(next_s, rig.now_s) + kReplyPatience_s;
    while (rig.now_s < next_s || (replies.count() < request.replies.size() && rig.now_s < give_up_s)) {
      rig.tick();
      replies.feed(rig.sdh2_pipe.host());
    }
    if (rig.now_s > next_s) shift_s += rig.now_s - next_s;
    if (first_move) {
      moved_once = true;
      // The finger axes; after a selgrip the firmware disables the base.
      const AxisStates states = rig.joints.axis_states();
      outcome.enabled_after_first_move =
          std::none_of(states.begin() + 1, states.end(), [](auto s) { return s == sdh::sdh2::AxisState::disabled; });
    }
    const std::vector<std::string> got = replies.take();
    REQUIRE(got.size() == request.replies.size());
    for (std::size_t i = 0; i < got.size(); ++i) {
      const Shape want = shape(request.replies[i]);
      const Shape have = shape(got[i]);
      CAPTURE(request.replies[i], got[i]);
      if (!measured(want)) {
        CHECK(got[i] == request.replies[i]);
        continue;
      }
      CHECK(have.name == want.name);
      CHECK(have.values.size() == want.values.size());
      const bool pos = have.name == "#83 0" || have.name == "POS";
      if (pos && have.values.size() >= 3) outcome.axis2_deg.push_back(std::stod(have.values[2]));
    }
  }
  // The close's power=0 was answered; the program goes.
  for (int i = 0; i < 100; ++i) rig.tick();
  rig.sdh2_port.set_connected(false);
  for (std::size_t a = 0; a < kAxisCount; ++a) outcome.travel_deg += rig.travel_deg[a] - travel_before[a];
  return outcome;
}

bool moves_the_hand(const std::string& label) {
  for (const char* demo :
       {"demo-simple", "demo-simple2", "demo-simple3", "demo-velocity-acceleration", "demo-griphand"})
    if (label == demo) return true;
  return false;
}

}  // namespace

TEST_CASE("SDHLibrary-CPP's demos, replayed: every reply as the library had it, every program moves the hand") {
  const std::vector<Session> sessions = read_transcript("sdhlibrary-sdh2.transcript");
  REQUIRE(sessions.size() >= 10);
  Rig rig;
  double shift_s = 0.0;
  std::map<std::string, int> runs;
  for (const Session& session : sessions) {
    CAPTURE(session.number, session.label);
    const SessionOutcome outcome = replay_sdh2_session(rig, session, shift_s);
    const int run = ++runs[session.label];
    if (moves_the_hand(session.label)) {
      CHECK(outcome.travel_deg > 5.0);
      // Every program's close powered the axes off; the next program's first m (or grasp)
      // enables them.
      if (run > 1) {
        CHECK(outcome.disabled_before_first_move);
        CHECK(outcome.enabled_after_first_move);
      }
    }
    if (session.label == "demo-velocity-acceleration") {
      // con=2, then v for axis 2 alone, back and forth between -10° and 10°.
      REQUIRE(!outcome.axis2_deg.empty());
      CHECK(*std::min_element(outcome.axis2_deg.begin(), outcome.axis2_deg.end()) < -9.0);
      CHECK(*std::max_element(outcome.axis2_deg.begin(), outcome.axis2_deg.end()) > 9.0);
    }
  }
  CHECK(runs["demo-simple"] == 2);
  CHECK(runs["demo-velocity-acceleration"] == 2);
}

namespace {

/// The controller's packets as the transcript writes them ("dsa 01 00 00 …"), frames counted
/// and checked apart; bytes outside packets (the power-up's ESC[5n) are skipped.
class DsaconReplies {
 public:
  void feed(sdh::link::ByteChannel& host) {
    std::array<std::uint8_t, 2048> chunk{};
    while (const std::size_t n = host.receive(chunk))
      buffer_.insert(buffer_.end(), chunk.begin(), chunk.begin() + static_cast<std::ptrdiff_t>(n));
    static constexpr std::array<std::uint8_t, 3> kPreamble{0xAA, 0xAA, 0xAA};
    for (;;) {
      buffer_.erase(buffer_.begin(), std::search(buffer_.begin(), buffer_.end(), kPreamble.begin(), kPreamble.end()));
      if (buffer_.size() < 6) return;
      const std::size_t len = buffer_[4] | (buffer_[5] << 8);
      const std::size_t total = 6 + len + (len > 0 ? 2 : 0);
      if (buffer_.size() < total) return;
      const std::span<const std::uint8_t> payload(buffer_.data() + 6, len);
      if (buffer_[3] == 0x00) {
        ++frames_;
        sdh::dsacon::TactileFrame frame;
        if (sdh::dsacon::decode_frame(payload, sdh::dsacon::SensorLayout{}, frame) != sdh::dsacon::FrameError::none)
          ++bad_frames_;
      } else {
        char hex[4];
        std::snprintf(hex, sizeof hex, "%02x", buffer_[3]);
        std::string text = std::string("dsa ") + hex;
        for (const std::uint8_t b : payload) {
          std::snprintf(hex, sizeof hex, " %02x", b);
          text += hex;
        }
        replies_.push_back(text);
      }
      buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(total));
    }
  }
  std::vector<std::string> take() { return std::exchange(replies_, {}); }
  int take_frames() { return std::exchange(frames_, 0); }
  std::size_t count() const { return replies_.size(); }
  int frames() const { return frames_; }
  int bad_frames() const { return bad_frames_; }
  void drop() { buffer_.clear(); }

 private:
  std::vector<std::uint8_t> buffer_;
  std::vector<std::string> replies_;
  int frames_ = 0;
  int bad_frames_ = 0;
};

}  // namespace

TEST_CASE("SDHLibrary-CPP's demo-dsa, replayed: the controller's answers exactly, single frames one each") {
  const std::vector<Session> sessions = read_transcript("sdhlibrary-dsacon.transcript");
  REQUIRE(sessions.size() >= 4);
  Rig rig;
  DsaconReplies replies;
  std::vector<std::uint8_t> packet(sdh::dsacon::kMaxPacketBytes);
  int frames_seen = 0;
  double shift_s = 0.0;
  for (const Session& session : sessions) {
    for (std::size_t k = 0; k < session.requests.size(); ++k) {
      const Request& request = session.requests[k];
      CAPTURE(session.number, session.label, k, request.text);
      while (rig.now_s < request.t_s + kStartOffset_s + shift_s) rig.tick();
      rig.tactile_port.set_connected(true);
      REQUIRE(request.text.rfind("dsa ", 0) == 0);
      const std::vector<std::uint8_t> bytes = from_hex(request.text.substr(4));
      REQUIRE(!bytes.empty());
      const std::size_t size = sdh::dsacon::encode_packet(bytes[0], std::span(bytes).subspan(1), std::span(packet));
      REQUIRE(size > 0);
      sends(rig.tactile_pipe.host(),
            std::vector<std::uint8_t>(packet.begin(), packet.begin() + static_cast<std::ptrdiff_t>(size)));
      std::vector<std::string> want;
      int want_frames = 0;
      for (const std::string& r : request.replies) {
        if (r == "frame") {
          ++want_frames;
        } else if (r.rfind("raw ", 0) != 0) {
          want.push_back(r);
        }
      }
      // Until the recording's next request, and past it while a reply is still to come. After a
      // session's last request, as long as its frames took at 30 per second: the program was
      // stopped while the controller pushed.
      const bool last = k + 1 == session.requests.size();
      const double next_s =
          last ? rig.now_s + 0.05 + want_frames / 30.0 : session.requests[k + 1].t_s + kStartOffset_s + shift_s;
      const double give_up_s = std::max(next_s, rig.now_s) + kReplyPatience_s;
      while (rig.now_s < next_s || (replies.count() < want.size() && rig.now_s < give_up_s)) {
        rig.tick();
        replies.feed(rig.tactile_pipe.host());
      }
      if (!last && rig.now_s > next_s) shift_s += rig.now_s - next_s;
      CHECK(replies.take() == want);
      // A single frame is one frame; a pushed stream about as many as the library had.
      const int frames = replies.take_frames();
      frames_seen += frames;
      if (want_frames <= 1) {
        CHECK(frames == want_frames);
      } else {
        CHECK(std::abs(frames - want_frames) <= 2 + want_frames / 5);
      }
    }
    // The program goes; what it left unread goes with its socket.
    rig.tactile_port.set_connected(false);
    replies.feed(rig.tactile_pipe.host());
    replies.take();
    replies.take_frames();
    replies.drop();
  }
  CHECK(frames_seen > 100);
  CHECK(replies.bad_frames() == 0);
}
