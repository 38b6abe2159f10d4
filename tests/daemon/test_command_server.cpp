// SPDX-License-Identifier: Apache-2.0
// The command socket's server on a real Unix socket: lines in, replies out in command order,
// what it answers itself, watch fan-out, bounded lines and buffers. The control thread's side of
// the queues is played by the test, which answers requests as the control tick would.
#include "command_server.hpp"
#include "line_assembler.hpp"
#include "socket_settings.hpp"

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

using namespace sdh;
using namespace sdh::daemon;

namespace {

struct Listener {
  Listener() {
    char pattern[] = "/tmp/sdh-server-test-XXXXXX";
    dir = mkdtemp(pattern);
    path = dir + "/command.sock";
    fd = socket(AF_UNIX, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    sockaddr_un address{};
    address.sun_family = AF_UNIX;
    std::strncpy(address.sun_path, path.c_str(), sizeof address.sun_path - 1);
    REQUIRE(bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) == 0);
    REQUIRE(listen(fd, 16) == 0);
  }
  ~Listener() {
    close(fd);
    unlink(path.c_str());
    rmdir(dir.c_str());
  }
  std::string dir, path;
  int fd = -1;
};

/// A blocking client with a receive timeout, reading whole lines.
struct TestClient {
  explicit TestClient(const std::string& path) {
    fd = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    sockaddr_un address{};
    address.sun_family = AF_UNIX;
    std::strncpy(address.sun_path, path.c_str(), sizeof address.sun_path - 1);
    REQUIRE(connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) == 0);
    timeval timeout{0, 20'000};
    setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
  }
  ~TestClient() { close(fd); }
  void send_text(const std::string& text) const {
    REQUIRE(::send(fd, text.data(), text.size(), MSG_NOSIGNAL) == static_cast<ssize_t>(text.size()));
  }
  /// Reads what has arrived; returns false when the server closed the connection.
  bool read_available() {
    char buffer[4096];
    const ssize_t n = recv(fd, buffer, sizeof buffer, 0);
    if (n == 0) return false;
    if (n > 0) received.append(buffer, static_cast<std::size_t>(n));
    return true;
  }
  /// Complete lines received so far, consumed.
  std::vector<std::string> lines() {
    std::vector<std::string> out;
    std::size_t end;
    while ((end = received.find('\n')) != std::string::npos) {
      out.push_back(received.substr(0, end));
      received.erase(0, end + 1);
    }
    return out;
  }
  int fd = -1;
  std::string received;
};

OperatorReply ok_reply(const OperatorRequest& request) {
  OperatorReply r;
  r.id = request.id;
  r.verb = request.verb;
  r.steps = request.steps;
  r.queued = request.steps;
  return r;
}

/// A clock the test moves.
struct FakeClock {
  double now_s = 1000.0;
  std::function<double()> function() {
    return [this] { return now_s; };
  }
};

struct Rig {
  explicit Rig(ServerSettings settings = {}, CommandServer::Log log = {})
      : queues(std::make_unique<ControlQueues>()),
        server(listener.fd, *queues, with_clock(std::move(settings)), std::move(log)) {
    server.set_control_running(true);
  }
  ServerSettings with_clock(ServerSettings settings) {
    if (!settings.clock) settings.clock = clock.function();
    return settings;
  }
  /// Answers what the control thread was asked.
  void answer(const std::function<OperatorReply(const OperatorRequest&)>& answer) {
    while (auto request = queues->requests.try_pop()) {
      requests.push_back(*request);
      if (answer) REQUIRE(queues->replies.try_push(answer(*request)));
    }
  }
  /// Takes what the control thread was asked without answering yet; returns how many wait.
  std::size_t take() {
    while (auto request = queues->requests.try_pop()) taken.push_back(*request);
    return taken.size();
  }
  void answer_taken() {
    for (const OperatorRequest& request : taken) {
      requests.push_back(request);
      REQUIRE(queues->replies.try_push(ok_reply(request)));
    }
    taken.clear();
  }
  /// Serves until `client` has `count` complete lines, answering requests with `answer`.
  std::vector<std::string> serve(TestClient& client, std::size_t count,
                                 const std::function<OperatorReply(const OperatorRequest&)>& answer_with = {}) {
    std::vector<std::string> got;
    for (int i = 0; i < 500 && got.size() < count; ++i) {
      server.poll(1);
      answer(answer_with);
      server.poll(0);
      if (!client.read_available()) break;
      for (auto& line : client.lines()) got.push_back(line);
    }
    return got;
  }
  FakeClock clock;
  Listener listener;
  std::unique_ptr<ControlQueues> queues;
  CommandServer server;
  std::vector<OperatorRequest> requests;
  std::vector<OperatorRequest> taken;
};

}  // namespace

TEST_CASE("the server answers help, status and bad lines itself, with stable codes") {
  Rig rig;
  TestClient client(rig.listener.path);
  client.send_text("help\nstatus\nfrobnicate\ncw 0\n\r\n   \nstatus --json\n");
  const auto lines = rig.serve(client, 5);
  REQUIRE(lines.size() == 5);
  CHECK(lines[0] == "ok close open cw [n] ccw [n] stop status [--json] watch clear dump help");
  CHECK(lines[1].rfind("ok state=init grasped=no phi_deg=0.000 force_n=0.00,0.00 faults=none links=down,down "
                       "axes=off after_axes=none queued=0",
                       0) == 0);
  CHECK(lines[2] == "err 1 unknown command 'frobnicate'; try help");
  CHECK(lines[3].rfind("err 2 bad argument '0'", 0) == 0);
  CHECK(lines[4].rfind("ok {\"tick\":0,", 0) == 0);
  CHECK(lines[4].find("\"loop\":{\"rate_hz\":") != std::string::npos);
  CHECK(lines[4].find("\"limits\":{\"turn_step_deg\":0.25,\"friction_coefficient\":0.4,\"max_squeeze_mm\":6,"
                      "\"max_grip_force_n\":8,\"max_input_age_s\":0.25,\"max_queued_steps\":50}") != std::string::npos);
  CHECK(lines[4].back() == '}');
  CHECK(rig.requests.empty());
  CHECK(rig.server.counters().bad_lines == 2);
}

TEST_CASE("motion commands go to the control thread and replies keep the client's order") {
  Rig rig;
  TestClient client(rig.listener.path);
  client.send_text("cw 3\nhelp\nccw\nstop\n");
  const auto lines = rig.serve(client, 4, ok_reply);
  REQUIRE(lines.size() == 4);
  CHECK(lines[0] == "ok cw 3 queued=3");
  CHECK(lines[1].rfind("ok close open", 0) == 0);  // answered at once, sent after the cw reply
  CHECK(lines[2] == "ok ccw 1 queued=1");
  CHECK(lines[3] == "ok stop cancelled=0");
  REQUIRE(rig.requests.size() == 3);
  CHECK(rig.requests[0].verb == Verb::cw);
  CHECK(rig.requests[0].steps == 3);
}

TEST_CASE("the control thread's refusals become err lines with their codes") {
  Rig rig;
  TestClient client(rig.listener.path);
  client.send_text("cw 60\nclose\nclear\n");
  const auto lines = rig.serve(client, 3, [](const OperatorRequest& request) {
    OperatorReply r = ok_reply(request);
    r.ok = false;
    if (request.verb == Verb::cw) {
      r.error = CommandError::queue_full;
      r.queued = 45;
      r.max_queued = 50;
    } else if (request.verb == Verb::close) {
      r.error = CommandError::refused;
      r.refusal = Refusal::already_grasped;
    } else {
      r.error = CommandError::fault_persists;
      r.faults.add(Fault::tactile_stale);
    }
    return r;
  });
  REQUIRE(lines.size() == 3);
  CHECK(lines[0] == "err 5 cw 60 does not fit: 45 steps waiting, 50 at most");
  CHECK(lines[1] == "err 6 close refused: already_grasped");
  CHECK(lines[2] == "err 7 still present: tactile_stale (no tactile frame for tactile_stale_s)");
}

TEST_CASE("commands for the control thread before it runs are answered not_ready") {
  Rig rig;
  rig.server.set_control_running(false);
  TestClient client(rig.listener.path);
  client.send_text("close\nstop\nclear\nhelp\n");
  const auto lines = rig.serve(client, 4);
  REQUIRE(lines.size() == 4);
  CHECK(lines[0] == "err 8 close refused: the hand is not up yet");
  CHECK(lines[1] == "err 8 stop refused: the hand is not up yet");
  CHECK(lines[2] == "err 8 clear refused: the hand is not up yet");
  CHECK(lines[3].rfind("ok close open", 0) == 0);
  CHECK(rig.queues->requests.empty());
}

TEST_CASE("no more requests are in flight than the reply queue holds: the rest wait, none is lost") {
  Rig rig;
  TestClient client(rig.listener.path);
  std::string burst;
  for (std::size_t i = 0; i < ReplyQueue::capacity() + 6; ++i) burst += "stop\n";
  client.send_text(burst);
  // The control thread takes nothing yet: the first 64 wait for it, the others wait to be read.
  for (int i = 0; i < 20; ++i) rig.server.poll(1);
  CHECK(rig.take() == std::min<std::size_t>(ReplyQueue::capacity(), ServerSettings{}.max_pending_replies));
  rig.answer_taken();
  const auto lines = rig.serve(client, ReplyQueue::capacity() + 6, ok_reply);
  REQUIRE(lines.size() == ReplyQueue::capacity() + 6);
  for (const auto& line : lines) CHECK(line == "ok stop cancelled=0");
  CHECK(rig.server.counters().busy == 0);
}

TEST_CASE("the last requests in flight are kept for stop and open") {
  ServerSettings many;
  many.max_pending_replies = 1000;
  Rig rig(many);
  TestClient turner(rig.listener.path);
  TestClient stopper(rig.listener.path);
  std::string burst;
  for (std::size_t i = 0; i < ReplyQueue::capacity(); ++i) burst += "cw\n";
  turner.send_text(burst);
  for (int i = 0; i < 20; ++i) rig.server.poll(1);
  const std::size_t turns = rig.take();
  CHECK(turns == ReplyQueue::capacity() - 8);
  stopper.send_text("stop\nopen\n");
  for (int i = 0; i < 20; ++i) rig.server.poll(1);
  CHECK(rig.take() == turns + 2);
  CHECK(rig.taken.back().verb == Verb::open);
  rig.answer_taken();
  const auto lines = rig.serve(stopper, 2, ok_reply);
  CHECK(lines == std::vector<std::string>{"ok stop cancelled=0", "ok open"});
}

TEST_CASE("the socket's configured limits are the server's: requests in flight and those kept for stop and open") {
  const ConfigResult config = parse_config(
      "[socket]\nmax_requests_in_flight = 20\nstop_open_reserve = 3\nmax_pending_replies = 500\ncontrol_slots = 5\n"
      "control_idle_timeout_s = 30\nlog_lines_per_window = 40\nlog_window_s = 60\n"
      "[links.tactile]\ndevice = \"/dev/ttyUSB0\"\n",
      "limits.toml");
  INFO(config.error);
  REQUIRE(config.config);
  const ServerSettings settings = socket_settings(*config.config);
  CHECK(settings.control_slots == 5);
  CHECK(settings.control_idle_timeout_s == 30.0);
  CHECK(settings.log_lines_per_window == 40);
  CHECK(settings.log_window_s == 60.0);
  Rig rig(settings);
  TestClient turner(rig.listener.path);
  TestClient stopper(rig.listener.path);
  std::string burst;
  for (int i = 0; i < 40; ++i) burst += "cw\n";
  turner.send_text(burst);
  for (int i = 0; i < 20; ++i) rig.server.poll(1);
  // 20 in flight, 3 of them kept for stop and open: 17 turns go, the rest wait.
  CHECK(rig.take() == 17);
  stopper.send_text("stop\nopen\nstop\nopen\n");
  for (int i = 0; i < 20; ++i) rig.server.poll(1);
  CHECK(rig.take() == 20);
  rig.answer_taken();
  // The second open waited for a reply to make room, and got through then.
  const auto lines = rig.serve(stopper, 4, ok_reply);
  CHECK(lines == std::vector<std::string>{"ok stop cancelled=0", "ok open", "ok stop cancelled=0", "ok open"});
}

TEST_CASE("a client writing 1,000 commands before it reads gets 1,000 replies, in order") {
  Rig rig;
  TestClient client(rig.listener.path);
  // Half go to the control thread, half are status --json replies of over a kilobyte: 0.7 MB in
  // all, far more than the output buffer and the socket hold, so the server must stop reading.
  std::string commands;
  for (int i = 0; i < 500; ++i) commands += "cw 1\nstatus --json\n";
  client.send_text(commands);
  std::vector<std::string> lines;
  for (int i = 0; i < 20000 && lines.size() < 1000; ++i) {
    rig.server.poll(0);
    rig.answer(ok_reply);
    rig.server.poll(0);
    while (client.read_available() && !client.received.empty()) {
      for (auto& line : client.lines()) lines.push_back(line);
      if (client.received.empty()) break;
    }
  }
  REQUIRE(lines.size() == 1000);
  for (std::size_t i = 0; i < lines.size(); i += 2) {
    CHECK(lines[i] == "ok cw 1 queued=1");
    CHECK(lines[i + 1].rfind("ok {\"tick\":0,", 0) == 0);
  }
  CHECK(rig.requests.size() == 500);
  CHECK(rig.server.counters().clients == 1);
  CHECK(rig.server.counters().busy == 0);
}

TEST_CASE("an overlong line is refused once and the next line is served") {
  Rig rig;
  TestClient client(rig.listener.path);
  client.send_text(std::string(300, 'x') + "\nhelp\n");
  const auto lines = rig.serve(client, 2);
  REQUIRE(lines.size() == 2);
  CHECK(lines[0] == "err 3 line longer than 256 bytes, ignored");
  CHECK(lines[1].rfind("ok close", 0) == 0);
}

TEST_CASE("watchers get one JSON line per telemetry record, others get none") {
  Rig rig;
  TestClient watcher(rig.listener.path);
  TestClient other(rig.listener.path);
  watcher.send_text("watch\n");
  REQUIRE(rig.serve(watcher, 1) == std::vector<std::string>{"ok watch"});
  for (std::uint64_t tick = 1; tick <= 3; ++tick) {
    Telemetry t;
    t.tick = tick;
    REQUIRE(rig.queues->telemetry.try_push(t));
  }
  const auto lines = rig.serve(watcher, 3);
  REQUIRE(lines.size() == 3);
  CHECK(lines[0].rfind("{\"tick\":1,", 0) == 0);
  CHECK(lines[2].rfind("{\"tick\":3,", 0) == 0);
  other.read_available();
  CHECK(other.lines().empty());
  CHECK(rig.server.latest_telemetry().tick == 3);
}

TEST_CASE("a client that stops reading loses watch lines, keeps its replies, and nobody else waits") {
  ServerSettings small;
  small.max_output_bytes = 4096;
  Rig rig(small);
  TestClient sleeper(rig.listener.path);
  sleeper.send_text("watch\n");
  for (int i = 0; i < 2000; ++i) {
    Telemetry t;
    t.tick = static_cast<std::uint64_t>(i);
    rig.queues->telemetry.try_push(t);
    rig.server.poll(0);
  }
  CHECK(rig.server.counters().watch_lines_dropped > 0);
  // Replies that cannot fit either: they wait, and so do its further commands.
  std::string many;
  for (int i = 0; i < 400; ++i) many += "help\n";
  sleeper.send_text(many);
  for (int i = 0; i < 50; ++i) rig.server.poll(1);
  CHECK(rig.server.counters().clients == 1);
  CHECK(rig.server.counters().lines < 400);

  TestClient other(rig.listener.path);
  other.send_text("help\n");
  REQUIRE(rig.serve(other, 1).size() == 1);

  // Not reading for the idle timeout is being idle: it goes then.
  rig.clock.now_s += ServerSettings{}.idle_timeout_s + 1;
  other.send_text("help\n");
  for (int i = 0; i < 5; ++i) rig.server.poll(1);
  CHECK(rig.server.counters().slow_clients_dropped == 1);
  CHECK(rig.server.counters().clients == 1);
}

TEST_CASE("a client that sends nothing for the idle timeout is disconnected, a watcher keeping up is not") {
  ServerSettings settings;
  settings.idle_timeout_s = 60;
  std::vector<std::pair<LogEvent, std::string>> log;
  Rig rig(settings,
          [&](LogEvent kind, const std::string& line, std::span<const LogField>) { log.emplace_back(kind, line); });
  TestClient idle(rig.listener.path);
  TestClient talker(rig.listener.path);
  TestClient watcher(rig.listener.path);
  watcher.send_text("watch\n");
  REQUIRE(rig.serve(watcher, 1) == std::vector<std::string>{"ok watch"});
  for (int step = 0; step < 10; ++step) {
    rig.clock.now_s += 5.9;  // 59 s in all
    talker.send_text("status\n");
    rig.serve(talker, 1);
  }
  CHECK(rig.server.counters().clients == 3);
  rig.clock.now_s += 1.5;
  for (int i = 0; i < 5; ++i) rig.server.poll(1);
  CHECK(rig.server.counters().clients == 2);  // the idle one
  CHECK(rig.server.counters().idle_clients_dropped == 1);
  CHECK_FALSE(idle.read_available());  // closed
  REQUIRE(!log.empty());
  CHECK(log.back().first == LogEvent::client_dropped);
  CHECK(log.back().second.find("idle for 60 s") != std::string::npos);
  // The watcher took everything it was sent (no telemetry came): keeping up, not idle. The talker
  // sent its last line 1.5 s ago.
  rig.clock.now_s += 59;
  for (int i = 0; i < 5; ++i) rig.server.poll(1);
  CHECK(rig.server.counters().clients == 1);
  CHECK(watcher.read_available());
  talker.read_available();
  CHECK_FALSE(talker.read_available());
}

TEST_CASE("with every client slot taken, stop, open and status still get through a control slot") {
  std::vector<std::unique_ptr<TestClient>> hogs;
  Rig rig;
  const std::size_t slots = ServerSettings{}.max_clients;
  for (std::size_t i = 0; i < slots; ++i) {
    hogs.push_back(std::make_unique<TestClient>(rig.listener.path));
    rig.server.poll(0);
  }
  for (int i = 0; i < 5; ++i) rig.server.poll(1);
  REQUIRE(rig.server.counters().clients == slots);
  TestClient operator_client(rig.listener.path);
  operator_client.send_text("watch\ncw\nstop\nopen\nstatus\n");
  const auto lines = rig.serve(operator_client, 5, ok_reply);
  REQUIRE(lines.size() == 5);
  CHECK(lines[0] ==
        "err 10 watch not allowed: all 32 client slots are taken; this connection has a control slot, "
        "for stop, open, status and help only");
  CHECK(lines[1].rfind("err 10 cw not allowed", 0) == 0);
  CHECK(lines[2] == "ok stop cancelled=0");
  CHECK(lines[3] == "ok open");
  CHECK(lines[4].rfind("ok state=", 0) == 0);
  CHECK(rig.server.counters().control_slot_connections == 1);

  // Control slots taken too: the oldest without a reply due leaves for the newest.
  TestClient second(rig.listener.path);
  TestClient third(rig.listener.path);
  for (int i = 0; i < 5; ++i) rig.server.poll(1);
  CHECK(rig.server.counters().control_slot_evictions == 1);
  operator_client.read_available();
  CHECK_FALSE(operator_client.read_available());
  third.send_text("stop\n");
  CHECK(rig.serve(third, 1, ok_reply) == std::vector<std::string>{"ok stop cancelled=0"});

  // An ordinary slot freed: the connection in a control slot is an ordinary one again.
  hogs.pop_back();
  for (int i = 0; i < 5; ++i) rig.server.poll(1);
  second.send_text("watch\n");
  CHECK(rig.serve(second, 1) == std::vector<std::string>{"ok watch"});
}

TEST_CASE("a read-only peer may watch and ask for status, motion commands are refused clearly") {
  ServerSettings settings;
  settings.may_control = [](const PeerCredentials&) { return false; };
  settings.control_group = "sdh-operators";
  Rig rig(settings);
  TestClient viewer(rig.listener.path);
  viewer.send_text("close\ncw 3\nstop\nclear\nopen\nstatus\nhelp\nwatch\n");
  const auto lines = rig.serve(viewer, 8, ok_reply);
  REQUIRE(lines.size() == 8);
  CHECK(lines[0] ==
        "err 10 close not allowed: this connection is read-only (its user is not in the group "
        "sdh-operators, socket.control_group); status, watch and help only");
  for (std::size_t i = 1; i < 5; ++i) CHECK(lines[i].rfind("err 10 ", 0) == 0);
  CHECK(lines[5].rfind("ok state=", 0) == 0);
  CHECK(lines[6].rfind("ok close open", 0) == 0);
  CHECK(lines[7] == "ok watch");
  CHECK(rig.requests.empty());
  CHECK(rig.server.counters().not_allowed == 5);
}

TEST_CASE("connections beyond the accept rate wait in the backlog and are taken in turn") {
  ServerSettings settings;
  settings.max_accepts_per_s = 5;
  Rig rig(settings);
  std::vector<std::unique_ptr<TestClient>> clients;
  for (int i = 0; i < 12; ++i) clients.push_back(std::make_unique<TestClient>(rig.listener.path));
  for (int i = 0; i < 10; ++i) rig.server.poll(1);
  CHECK(rig.server.counters().connections == 5);
  CHECK(rig.server.counters().accepts_delayed == 1);
  rig.clock.now_s += 0.5;
  for (int i = 0; i < 10; ++i) rig.server.poll(1);
  CHECK(rig.server.counters().connections == 7);
  rig.clock.now_s += 2.0;
  for (int i = 0; i < 10; ++i) rig.server.poll(1);
  CHECK(rig.server.counters().connections == 12);
  CHECK(rig.server.counters().refused_connections == 0);
  // The last one waited and is served as any other.
  clients.back()->send_text("help\n");
  CHECK(rig.serve(*clients.back(), 1).size() == 1);
}

TEST_CASE("a reconnect loop's journal lines are bounded: a summary line instead of a line each") {
  std::vector<std::string> log;
  std::vector<LogEvent> kinds;
  ServerSettings settings;
  settings.max_accepts_per_s = 1000;
  Rig rig(settings, [&](LogEvent kind, const std::string& line, std::span<const LogField>) {
    log.push_back(line);
    kinds.push_back(kind);
  });
  for (int i = 0; i < 200; ++i) {
    {
      TestClient client(rig.listener.path);
      rig.server.poll(0);
    }
    rig.server.poll(0);
    rig.clock.now_s += 0.01;  // 2 s in all: one window
  }
  for (int i = 0; i < 5; ++i) rig.server.poll(1);
  CHECK(log.size() == ServerSettings{}.log_lines_per_window);
  rig.clock.now_s += 10;
  rig.server.poll(0);
  REQUIRE(log.size() == ServerSettings{}.log_lines_per_window + 1);
  const std::string uid = std::to_string(getuid());
  INFO(log.back());
  CHECK(log.back().rfind("200 connections and 200 disconnections in the last 10 s; 390 of their lines not logged one "
                         "by one (uid " +
                             uid,
                         0) == 0);
  CHECK(rig.server.counters().log_lines_suppressed == 390);
  CHECK(kinds.back() == LogEvent::client_lines_summarised);
  // A quiet window after it: each line again.
  {
    TestClient client(rig.listener.path);
    rig.server.poll(1);
  }
  for (int i = 0; i < 5; ++i) rig.server.poll(1);
  CHECK(log.size() == ServerSettings{}.log_lines_per_window + 3);
}

TEST_CASE("replies still go out after the client has finished sending") {
  Rig rig;
  TestClient client(rig.listener.path);
  client.send_text("status\n");
  shutdown(client.fd, SHUT_WR);
  const auto lines = rig.serve(client, 1);
  REQUIRE(lines.size() == 1);
  CHECK(lines[0].rfind("ok state=", 0) == 0);
}

TEST_CASE("line assembler: CRLF, chunking, overlong lines") {
  LineAssembler lines;
  std::vector<std::pair<std::string, bool>> got;
  const auto collect = [&](std::string_view line, bool too_long) { got.emplace_back(std::string(line), too_long); };
  const std::string input =
      "cw 3\r\nst"
      "atus\n" +
      std::string(400, 'y') + "\nhelp\n";
  for (char c : input) lines.feed(std::span<const char>(&c, 1), collect);
  REQUIRE(got.size() == 4);
  CHECK(got[0] == std::make_pair(std::string("cw 3"), false));
  CHECK(got[1] == std::make_pair(std::string("status"), false));
  CHECK(got[2].second);
  CHECK(got[3] == std::make_pair(std::string("help"), false));
  CHECK(lines.pending() == 0);
}

TEST_CASE("connecting and leaving are logged with the peer's credentials as journal fields") {
  Listener listener;
  auto queues = std::make_unique<ControlQueues>();
  struct Entry {
    LogEvent kind;
    std::string line;
    std::vector<std::pair<std::string, std::string>> fields;
  };
  std::vector<Entry> log;
  CommandServer server(listener.fd, *queues, ServerSettings{},
                       [&](LogEvent kind, const std::string& line, std::span<const LogField> fields) {
                         Entry e{kind, line, {}};
                         for (const LogField& f : fields) e.fields.emplace_back(f.key, f.value);
                         log.push_back(e);
                       });
  {
    TestClient client(listener.path);
    for (int i = 0; i < 50 && log.empty(); ++i) server.poll(1);
  }
  for (int i = 0; i < 50 && log.size() < 2; ++i) server.poll(1);
  REQUIRE(log.size() == 2);
  const std::string pid = std::to_string(getpid());
  const std::string uid = std::to_string(getuid());
  CHECK(log[0].line.rfind("client 1 connected: pid " + pid + ", uid " + uid, 0) == 0);
  CHECK(log[1].line.rfind("client 1 disconnected: pid " + pid, 0) == 0);
  CHECK(log[0].kind == LogEvent::client_connected);
  CHECK(log[1].kind == LogEvent::client_left);
  for (const Entry& e : log) {
    REQUIRE(e.fields.size() >= 2);
    CHECK(e.fields[0] == std::pair<std::string, std::string>{"PEER_PID", pid});
    CHECK(e.fields[1] == std::pair<std::string, std::string>{"PEER_UID", uid});
    for (const auto& [key, value] : e.fields) CHECK(is_journal_field_name(key));
  }
}

TEST_CASE("the socket thread sleeps longer with no client, never past a quarter of the telemetry queue") {
  CHECK(socket_poll_ms(true, 100.0) == 5);
  CHECK(socket_poll_ms(false, 100.0) == 100);  // a quarter of the queue is 320 ms at 100 Hz
  // At 1000 Hz a quarter of the 128 records comes in 32 ms.
  CHECK(socket_poll_ms(false, 1000.0) == 32);
  CHECK(socket_poll_ms(false, 10.0) == 100);
}
