// SPDX-License-Identifier: Apache-2.0
// sdh-sim: the hand emulator live. Physics steps at 1 kHz on the wall clock, paced by
// clock_nanosleep on absolute CLOCK_MONOTONIC deadlines (so sleeping never accumulates drift),
// and both protocol servers are polled every millisecond on the same clock.
//
// Ground truth is sampled in the loop at --truth-rate (50 Hz) into a fixed-capacity queue, and
// written by a thread of its own to the truth file and the truth socket's readers, so neither a
// slow disk nor a slow reader can make a tick late.

#include "sdh/geometry.hpp"
#include "sdh/link/can_byte_channel.hpp"
#include "sdh/sdh_axes.hpp"
#include "sdh/sim/can_error_injector.hpp"
#include "sdh/sim/can_error_window.hpp"
#include "sdh/sim/dsacon_server.hpp"
#include "sdh/sim/fault_channel.hpp"
#include "sdh/sim/pty_channel.hpp"
#include "sdh/sim/scenario.hpp"
#include "sdh/sim/sdh2_server.hpp"
#include "sdh/sim/sim_options.hpp"
#include "sdh/sim/simulator.hpp"
#include "sdh/sim/simulator_joint_plant.hpp"
#include "sdh/sim/simulator_tactile_plant.hpp"
#include "sdh/sim/tcp_listen_channel.hpp"
#include "sdh/sim/truth_writer.hpp"
#include "sdh/version.hpp"

#include <array>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <exception>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace {

using namespace sdh::sim;

constexpr long kTick_ns = 1'000'000;
constexpr double kTick_s = 1e-3;
/// Further behind than this (a stopped process, a long page fault) the loop starts afresh from
/// now instead of running a burst of catch-up ticks.
constexpr long kMaxLag_ns = 100'000'000;

volatile std::sig_atomic_t g_stop = 0;
extern "C" void request_stop(int) { g_stop = 1; }
// Counted, not flagged: the loop toggles a fault once per signal, however late it looks.
volatile std::sig_atomic_t g_silence_signals = 0;
volatile std::sig_atomic_t g_dropout_signals = 0;
volatile std::sig_atomic_t g_rates_signals = 0;
volatile std::sig_atomic_t g_unplug_signals = 0;
extern "C" void count_silence_signal(int) { g_silence_signals = g_silence_signals + 1; }
extern "C" void count_dropout_signal(int) { g_dropout_signals = g_dropout_signals + 1; }
extern "C" void count_rates_signal(int) { g_rates_signals = g_rates_signals + 1; }
extern "C" void count_unplug_signal(int) { g_unplug_signals = g_unplug_signals + 1; }

void install_stop_handlers() {
  struct sigaction action {};
  action.sa_handler = request_stop;  // no SA_RESTART: the sleep returns at once
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  action.sa_handler = count_silence_signal;
  sigaction(SIGUSR1, &action, nullptr);
  action.sa_handler = count_dropout_signal;
  sigaction(SIGUSR2, &action, nullptr);
  action.sa_handler = count_rates_signal;
  sigaction(SIGRTMIN, &action, nullptr);
  action.sa_handler = count_unplug_signal;
  sigaction(SIGRTMIN + 1, &action, nullptr);
}

/// `window` opened now until further notice when it is not open at `now_s`, else closed now.
TimeWindow toggled(const TimeWindow& window, double now_s) {
  if (window.contains(now_s)) return {window.start_s, now_s};
  return {now_s, std::numeric_limits<double>::infinity()};
}

long long to_ns(const timespec& t) { return static_cast<long long>(t.tv_sec) * 1'000'000'000LL + t.tv_nsec; }
timespec from_ns(long long ns) {
  return {static_cast<time_t>(ns / 1'000'000'000LL), static_cast<long>(ns % 1'000'000'000LL)};
}
long long monotonic_ns() {
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  return to_ns(now);
}

struct Opened {
  std::unique_ptr<sdh::link::ByteChannel> channel;
  std::string error;
  std::uint16_t tcp_port = 0;  ///< the port listened on (--*-port 0 lets the kernel choose)
  PtyChannel* pty = nullptr;   ///< `channel` itself, when the stream is on a pseudo-terminal
};

/// The stream on a pseudo-terminal, with a symbolic link to its slave at `link_path`.
Opened open_pty_stream(const std::string& link_path) {
  auto opened = PtyChannel::open(link_path);
  if (!opened.channel) return {nullptr, opened.error};
  auto channel = std::make_unique<PtyChannel>(std::move(*opened.channel));
  PtyChannel* pty = channel.get();
  return {std::move(channel), "", 0, pty};
}

Opened open_stream(const SimOptions& options, sdh::link::CanStreamIds ids, std::uint16_t port) {
  if (options.transport == Transport::tcp) {
    auto opened = TcpListenChannel::open(port);
    if (!opened.channel) return {nullptr, opened.error};
    const std::uint16_t bound_port = opened.channel->port();
    return {std::make_unique<TcpListenChannel>(std::move(*opened.channel)), "", bound_port};
  }
  auto opened = sdh::link::CanByteChannel::open(options.interface, ids, sdh::link::StreamEnd::hand);
  if (!opened.channel) return {nullptr, opened.error};
  return {std::make_unique<sdh::link::CanByteChannel>(std::move(*opened.channel)), ""};
}

FaultConfig fault_config(const SimOptions& options, std::uint64_t stream) {
  FaultRates rates;
  rates.drop = options.drop_rate;
  rates.duplicate = options.duplicate_rate;
  rates.corrupt = options.corrupt_rate;
  rates.delay = options.delay_rate;
  rates.delay_s = options.delay_s;
  FaultConfig config;
  config.silence = {options.silence_start_s, options.silence_end_s};
  config.outgoing = rates;
  config.incoming = rates;
  config.seed = options.fault_seed + stream;  // the two streams' faults independent
  return config;
}

DsaconServerConfig dsacon_config(const SimOptions& options) {
  DsaconServerConfig config;
  config.boot_delay_s = options.tactile_boot_s;
  config.frame_blackout = {options.tactile_dropout_start_s, options.tactile_dropout_end_s};
  config.frame_drop_probability = options.tactile_drop_rate;
  config.frame_drop_seed = options.fault_seed + 2;  // independent of both streams' byte faults
  return config;
}

CanErrorWindow bus_fault_window(const SimOptions& options) {
  CanErrorKind state = CanErrorKind::active;  // none: a window without frames
  switch (options.bus_fault) {
    case BusFault::none: break;
    case BusFault::warning: state = CanErrorKind::warning; break;
    case BusFault::passive: state = CanErrorKind::passive; break;
    case BusFault::bus_off: state = CanErrorKind::bus_off; break;
  }
  return CanErrorWindow(state, {options.bus_fault_start_s, options.bus_fault_end_s});
}

/// Where the streams are, for the start-up line: "vcan0", "tcp 127.0.0.1, sdh2 port 2323, tactile
/// port 13000", or with a stream on a pseudo-terminal "tcp 127.0.0.1, sdh2 port 2323, tactile pty
/// /dev/pts/3 at PATH" (and "sdh2 pty /dev/pts/4 at PATH, crc16" for the SDH2 stream). With both
/// on pseudo-terminals the transport carries nothing: "pty only".
std::string streams_description(const SimOptions& options, const Opened& sdh2, const Opened& tactile) {
  const bool tcp = options.transport == Transport::tcp;
  std::string text = sdh2.pty && tactile.pty ? std::string("pty only")
                     : tcp                   ? std::string("tcp 127.0.0.1")
                                             : options.interface;
  if (sdh2.pty) {
    text += ", sdh2 pty " + std::string(sdh2.pty->slave_path()) + " at " + sdh2.pty->link_path() + ", crc16";
  } else if (tcp) {
    text += ", sdh2 port " + std::to_string(sdh2.tcp_port);
  }
  if (tactile.pty) return text + ", tactile pty " + tactile.pty->slave_path() + " at " + tactile.pty->link_path();
  return tcp ? text + ", tactile port " + std::to_string(tactile.tcp_port) : text;
}

/// SIGRTMIN+1 for one stream's pseudo-terminal (`name`: "sdh2" or "tactile"): pulled out when
/// in, put back when out.
void toggle_plugged(PtyChannel& pty, const char* name, double now_s) {
  if (pty.plugged()) {
    pty.unplug();
    std::printf("sdh-sim: SIGRTMIN+1: %s pty unplugged at %.3f s\n", name, now_s);
  } else if (pty.plug()) {
    std::printf("sdh-sim: SIGRTMIN+1: %s pty %s plugged in at %.3f s\n", name, pty.slave_path(), now_s);
  } else {
    std::printf("sdh-sim: SIGRTMIN+1: cannot plug the %s pty in: %s\n", name, std::strerror(pty.counters().last_errno));
  }
}

/// SIGRTMIN+1: every pseudo-terminal pulled out or put back.
void toggle_plugged(PtyChannel* sdh2, PtyChannel* tactile, double now_s) {
  if (!sdh2 && !tactile) std::printf("sdh-sim: SIGRTMIN+1: no stream is on a pseudo-terminal\n");
  if (sdh2) toggle_plugged(*sdh2, "sdh2", now_s);
  if (tactile) toggle_plugged(*tactile, "tactile", now_s);
  std::fflush(stdout);
}

void report_pty(const PtyChannel& pty, const char* name) {
  const PtyCounters& c = pty.counters();
  std::printf("sdh-sim: %s pty: %llu opens by a peer, %llu closes, %llu unplugs\n", name,
              static_cast<unsigned long long>(c.peer_opens), static_cast<unsigned long long>(c.peer_closes),
              static_cast<unsigned long long>(c.unplugs));
}

void report_truth(const TruthWriter& truth) {
  const TruthWriterCounters& c = truth.counters();
  std::printf("sdh-sim: truth: %llu lines, %llu samples lost to a full queue, %llu lines lost by the file\n",
              static_cast<unsigned long long>(c.lines_written), static_cast<unsigned long long>(c.samples_lost),
              static_cast<unsigned long long>(c.file_lines_lost));
  if (const TruthSocket* socket = truth.socket()) {
    const TruthSocketCounters& s = socket->counters();
    std::printf(
        "sdh-sim: truth socket: %llu readers (%llu refused), %llu lines sent, %llu dropped for "
        "readers that fell behind\n",
        static_cast<unsigned long long>(s.readers_accepted), static_cast<unsigned long long>(s.readers_refused),
        static_cast<unsigned long long>(s.lines_sent), static_cast<unsigned long long>(s.lines_dropped));
  }
}

/// One client's session on the SDH2 stream over TCP, reported when it ends: what it asked and
/// how far the axes' references went meanwhile, so that a script running client programs one
/// after the other can tell which of them moved the hand.
class Sdh2Sessions {
 public:
  /// After a tick's serving: `before` are the counters from before it, which a session that
  /// began in this tick (its first request may have come with the connection) starts from.
  void update(bool connected, const Sdh2ServerCounters& before, const Sdh2ServerCounters& counters,
              const PoseController& controller, double now_s) {
    if (connected && !open_) {
      open_ = true;
      ++sessions_;
      start_s_ = now_s;
      requests_ = before.requests;
      moves_ = before.moves;
      travel_deg_.fill(0.0);
      for (int a = 0; a < kAxes; ++a) last_rad_[a] = controller.reference_rad(a);
    }
    if (!open_) return;
    for (int a = 0; a < kAxes; ++a) {
      travel_deg_[a] += sdh::rad_to_deg(std::abs(controller.reference_rad(a) - last_rad_[a]));
      last_rad_[a] = controller.reference_rad(a);
    }
    if (connected) return;
    open_ = false;
    double total_deg = 0.0;
    for (const double deg : travel_deg_) total_deg += deg;
    std::printf(
        "sdh-sim: sdh2 session %llu ended after %.1f s: %llu requests, %llu moves, axes moved %.1f deg "
        "(%.1f %.1f %.1f %.1f %.1f %.1f %.1f)\n",
        static_cast<unsigned long long>(sessions_), now_s - start_s_,
        static_cast<unsigned long long>(counters.requests - requests_),
        static_cast<unsigned long long>(counters.moves - moves_), total_deg, travel_deg_[0], travel_deg_[1],
        travel_deg_[2], travel_deg_[3], travel_deg_[4], travel_deg_[5], travel_deg_[6]);
    std::fflush(stdout);
  }

 private:
  bool open_ = false;
  unsigned long long sessions_ = 0;
  double start_s_ = 0.0;
  std::uint64_t requests_ = 0;
  std::uint64_t moves_ = 0;
  std::array<double, kAxes> last_rad_{};
  std::array<double, kAxes> travel_deg_{};
};

int run(const SimOptions& options) {
  const Scenario scenario = load_scenario(options.scenario_path);
  SimConfig config{};
  config.start_rad[sdh::kBaseRotationAxis] = sdh::deg_to_rad(options.base_deg);
  for (int f = 0; f < 2; ++f) {
    config.tactile.gain[(f == 0 ? 0 : 2) * 2 + 1] = options.pad_scale[f];  // SDH2 finger 0 or 2, distal
    config.pad_load_n[f] = options.pad_load_n[f];
  }
  Simulator simulator(scenario, config);
  SimulatorJointPlant joints(simulator);
  SimulatorTactilePlant tactile(simulator, config.tactile.frame_rate_hz);

  Opened sdh2_stream = options.joints_pty_path.empty() ? open_stream(options, sdh::link::kSdh2CanIds, options.sdh2_port)
                                                       : open_pty_stream(options.joints_pty_path);
  if (!sdh2_stream.channel) {
    std::fprintf(stderr, "sdh-sim: %s\n", sdh2_stream.error.c_str());
    return 1;
  }
  Opened tactile_stream = options.tactile_pty_path.empty()
                              ? open_stream(options, sdh::link::kTactileCanIds, options.tactile_port)
                              : open_pty_stream(options.tactile_pty_path);
  if (!tactile_stream.channel) {
    std::fprintf(stderr, "sdh-sim: %s\n", tactile_stream.error.c_str());
    return 1;
  }
  std::unique_ptr<TruthWriter> truth;
  if (!options.truth_path.empty() || !options.truth_socket_path.empty()) {
    TruthWriter::Opened opened = TruthWriter::open(options.truth_path, options.truth_socket_path);
    if (!opened.writer) {
      std::fprintf(stderr, "sdh-sim: %s\n", opened.error.c_str());
      return 1;
    }
    truth = std::move(opened.writer);
  }
  std::optional<CanErrorInjector> bus_errors;
  if (options.bus_fault != BusFault::none) {
    CanErrorInjector::Opened opened = CanErrorInjector::open(options.interface);
    if (!opened.injector) {
      std::fprintf(stderr, "sdh-sim: %s\n", opened.error.c_str());
      return 1;
    }
    bus_errors.emplace(std::move(*opened.injector));
  }
  CanErrorWindow bus_fault = bus_fault_window(options);
  // Rates of 0 pass every byte through unchanged, so the decorators are always there.
  FaultChannel sdh2_channel(*sdh2_stream.channel, fault_config(options, 0));
  FaultChannel tactile_channel(*tactile_stream.channel, fault_config(options, 1));
  sdh2_channel.set_rates_active(!options.rates_paused);
  tactile_channel.set_rates_active(!options.rates_paused);
  Sdh2ServerConfig firmware;
  firmware.initially_powered = !options.unpowered;
  // On RS-232 the SDH2's binary messages carry a CRC16 both ways.
  if (sdh2_stream.pty) firmware.binary_crc = sdh::sdh2::BinaryCrc::crc16;
  Sdh2Server sdh2_server(joints, firmware);
  DsaconServer dsacon_server(tactile, dsacon_config(options));

  // The caller of a server services its channel: before, to take what arrived, and after, to
  // put the replies on the wire within the same tick.
  const auto serve = [](auto& server, FaultChannel& channel, double now_s) {
    channel.set_time(now_s);
    channel.service();
    server.poll(now_s, channel);
    channel.service();
  };

  install_stop_handlers();
  std::printf("sdh-sim: %s on %s\n", scenario.name.c_str(),
              streams_description(options, sdh2_stream, tactile_stream).c_str());
  for (int f = 0; f < 2; ++f) {
    if (options.pad_scale[f] != 1.0 || options.pad_load_n[f] > 0.0) {
      std::printf("sdh-sim: finger %d's fingertip pad reads %g times what it carries, a weight of %g N on it\n",
                  f == 0 ? 0 : 2, options.pad_scale[f], options.pad_load_n[f]);
    }
  }
  std::fflush(stdout);

  const auto truth_every_ticks = static_cast<long long>(std::lround(1000.0 / options.truth_rate_hz));
  if (truth) truth->start();
  const long long start_ns = monotonic_ns();
  const long long end_ns = options.seconds > 0.0 ? start_ns + std::llround(options.seconds * 1e9) : -1;
  long long deadline_ns = start_ns;
  long long ticks = 0;
  long long overruns = 0;
  std::sig_atomic_t silence_signals_seen = 0;
  std::sig_atomic_t dropout_signals_seen = 0;
  std::sig_atomic_t rates_signals_seen = 0;
  std::sig_atomic_t unplug_signals_seen = 0;
  Sdh2Sessions sessions;
  while (g_stop == 0) {
    deadline_ns += kTick_ns;
    const timespec deadline = from_ns(deadline_ns);
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &deadline, nullptr);
    const long long now_ns = monotonic_ns();
    if (end_ns >= 0 && now_ns >= end_ns) break;
    if (now_ns - deadline_ns > kTick_ns) ++overruns;
    if (now_ns - deadline_ns > kMaxLag_ns) deadline_ns = now_ns;

    simulator.step(kTick_s);
    // Servers and faults count from the start: --silence is given in seconds after it.
    const double now_s = static_cast<double>(now_ns - start_ns) * 1e-9;
    if (g_silence_signals != silence_signals_seen) {
      ++silence_signals_seen;
      const TimeWindow silence = toggled(sdh2_channel.silence(), now_s);
      sdh2_channel.set_silence(silence);
      tactile_channel.set_silence(silence);
      std::printf("sdh-sim: SIGUSR1: links %s at %.3f s\n", silence.contains(now_s) ? "silent" : "answering again",
                  now_s);
      std::fflush(stdout);
    }
    if (g_dropout_signals != dropout_signals_seen) {
      ++dropout_signals_seen;
      const TimeWindow dropout = toggled(dsacon_server.frame_blackout(), now_s);
      dsacon_server.set_frame_blackout(dropout);
      std::printf("sdh-sim: SIGUSR2: tactile frames %s at %.3f s\n",
                  dropout.contains(now_s) ? "stopped" : "pushed again", now_s);
      std::fflush(stdout);
    }
    if (g_rates_signals != rates_signals_seen) {
      ++rates_signals_seen;
      const bool active = !sdh2_channel.rates_active();
      sdh2_channel.set_rates_active(active);
      tactile_channel.set_rates_active(active);
      std::printf("sdh-sim: SIGRTMIN: byte faults %s at %.3f s\n", active ? "on" : "off", now_s);
      std::fflush(stdout);
    }
    if (g_unplug_signals != unplug_signals_seen) {
      ++unplug_signals_seen;
      toggle_plugged(sdh2_stream.pty, tactile_stream.pty, now_s);
    }
    const Sdh2ServerCounters before_serving = sdh2_server.counters();
    serve(sdh2_server, sdh2_channel, now_s);
    serve(dsacon_server, tactile_channel, now_s);
    if (options.transport == Transport::tcp) {
      sessions.update(sdh2_channel.connected(), before_serving, sdh2_server.counters(), simulator.controller(), now_s);
    }
    if (bus_errors) {
      // A frame the kernel refuses (its queue full) is due again next tick.
      if (const std::optional<CanErrorKind> kind = bus_fault.due(now_s); kind && bus_errors->inject(*kind)) {
        bus_fault.sent();
      }
    }
    if (truth && ticks % truth_every_ticks == 0) truth->push(simulator.truth());
    ++ticks;
  }
  std::printf(
      "sdh-sim: stopped after %.3f s of physics, %lld ticks (%lld late), %llu sdh2 requests, "
      "%llu frames (%llu left out by the dropout)\n",
      simulator.time_s(), ticks, overruns, static_cast<unsigned long long>(sdh2_server.counters().requests),
      static_cast<unsigned long long>(dsacon_server.counters().frames_sent),
      static_cast<unsigned long long>(dsacon_server.counters().frames_dropped));
  const Sdh2ServerCounters& sdh2 = sdh2_server.counters();
  std::printf(
      "sdh-sim: sdh2 motion requests: %llu (m %llu, target writes %llu, velocity writes %llu, power "
      "writes %llu)\n",
      static_cast<unsigned long long>(sdh2.motion_requests()), static_cast<unsigned long long>(sdh2.move_requests),
      static_cast<unsigned long long>(sdh2.target_writes), static_cast<unsigned long long>(sdh2.velocity_writes),
      static_cast<unsigned long long>(sdh2.power_writes));
  if (sdh2_stream.pty) {
    report_pty(*sdh2_stream.pty, "sdh2");
    std::printf("sdh-sim: sdh2 binary requests with a bad CRC16 refused (crc_error): %llu\n",
                static_cast<unsigned long long>(sdh2_server.parser_counters().crc_errors));
  }
  if (tactile_stream.pty) report_pty(*tactile_stream.pty, "tactile");
  if (truth) {
    truth->stop();
    report_truth(*truth);
  }
  if (bus_errors) {
    std::printf("sdh-sim: %llu error frames written, %llu refused by the kernel\n",
                static_cast<unsigned long long>(bus_errors->counters().sent),
                static_cast<unsigned long long>(bus_errors->counters().failed));
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const ParsedOptions parsed = parse_sim_options(std::vector<std::string>(argv + 1, argv + argc));
  if (!parsed.options) {
    if (parsed.version) {
      std::printf("sdh-sim %s\n", sdh::kVersion);
      return 0;
    }
    if (parsed.error.empty()) {
      std::fputs(parsed.help.c_str(), stdout);
      return 0;
    }
    std::fprintf(stderr, "sdh-sim: %s\nRun with --help for more information.\n", parsed.error.c_str());
    return 2;
  }
  try {
    return run(*parsed.options);
  } catch (const std::exception& e) {
    // Scenario and model errors: load_scenario's message names the file and the problem.
    std::fprintf(stderr, "sdh-sim: %s\n", e.what());
    return 1;
  }
}
