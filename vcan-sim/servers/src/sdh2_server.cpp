// SPDX-License-Identifier: Apache-2.0
#include "sdh/sim/sdh2_server.hpp"

#include "sdh/link/sdh2_hand_encode.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <type_traits>

namespace sdh::sim {

using sdh2::Command;
using sdh2::Encoding;
using sdh2::ReceivedRequest;
using sdh2::ReturnCode;

namespace {

constexpr AxisValues kZeros{};
constexpr AxisValues kOnes{1, 1, 1, 1, 1, 1, 1};

AxisValues negated(const AxisValues& values) {
  AxisValues out{};
  for (std::size_t i = 0; i < kAxisCount; ++i) out[i] = -values[i];
  return out;
}

/// Axis states and modes travel as numbers, like every other value.
template <class T>
double as_number(T value) {
  if constexpr (std::is_enum_v<T>) {
    return static_cast<double>(static_cast<int>(value));
  } else {
    return static_cast<double>(value);
  }
}

bool is_axis_request(const ReceivedRequest& request) { return request.axis != sdh2::kAllAxes; }

}  // namespace

Sdh2Server::Sdh2Server(JointPlant& plant, const Sdh2ServerConfig& config)
    : plant_(plant),
      config_(config),
      parser_(config.binary_crc),
      controller_(config.initial_controller),
      profile_(config.initial_profile) {
  const Sdh2Identity& id = config_.identity;
  // Power-on targets: where the hand is, clamped, so that a first `m` does not move it.
  const AxisValues actual = plant_.actual_angles_deg();
  for (std::size_t i = 0; i < kAxisCount; ++i)
    targets_.angles_deg[i] = std::clamp(actual[i], id.min_angles_deg[i], id.max_angles_deg[i]);
  targets_.velocities_deg_s = config_.initial_velocities_deg_s;
  targets_.accelerations_deg_s2 = config_.initial_accelerations_deg_s2;
  targets_.power = config_.initially_powered ? kOnes : kZeros;
  targets_.current_limits_a = config_.initial_current_limits_a;
  targets_.grip_currents_a = config_.initial_grip_currents_a;
  targets_.hold_currents_a = config_.initial_hold_currents_a;
  plant_.set_controller(controller_);
  plant_.set_velocity_profile(profile_);
  for (const Command command : {Command::p, Command::v, Command::a, Command::power, Command::ilim}) apply(command);
}

void Sdh2Server::poll(double now_s, link::ByteChannel& channel) {
  const bool connected = channel.connected();
  if (connected && !was_connected_) {
    ++counters_.reconnects;
    if (!config_.keep_stale_bytes_on_reconnect) {
      parser_.discard_pending();
      replies_.clear();
    }
  }
  was_connected_ = connected;

  if (grasp_end_.pending && now_s >= grasp_end_.at_s) finish_grasp();

  std::array<std::uint8_t, 256> chunk{};
  for (;;) {
    const std::size_t room = std::min(chunk.size(), parser_.free_space());
    const std::size_t n = room == 0 ? 0 : channel.receive(std::span(chunk).first(room));
    if (n > 0) parser_.feed(std::span(chunk).first(n));
    ReceivedRequest request;
    bool any = false;
    // A grasp under way is finished before the next request is read.
    while (!grasp_end_.pending && parser_.next(request)) {
      handle(request, now_s);
      any = true;
    }
    if (n == 0 && !any) break;
  }
  replies_.release(now_s, channel);
}

void Sdh2Server::handle(const ReceivedRequest& request, double now_s) {
  ++counters_.requests;
  count_motion_request(request);
  Answer reply;
  if (request.error == ReturnCode::ok && request.command == Command::selgrip) {
    reply = select_grasp(request, now_s);
  } else if (request.error == ReturnCode::ok && request.command == Command::grip) {
    reply = grip(request, now_s);
  } else {
    reply = answer(request);
  }
  if (reply.status != ReturnCode::ok) ++counters_.error_replies;
  queue_reply(request, reply, now_s);
}

void Sdh2Server::count_motion_request(const ReceivedRequest& request) {
  if (!request.command) return;
  const bool writes = request.value_count > 0;
  switch (*request.command) {
    case Command::m:
    case Command::selgrip:
    case Command::grip: ++counters_.move_requests; break;
    case Command::p:
    case Command::tpap: counters_.target_writes += writes ? 1 : 0; break;
    case Command::tvav: counters_.velocity_writes += writes ? 1 : 0; break;
    case Command::power: counters_.power_writes += writes ? 1 : 0; break;
    default: break;
  }
}

Sdh2Server::Answer Sdh2Server::answer(const ReceivedRequest& request) {
  Answer out;
  if (request.error != ReturnCode::ok || !request.command) {
    out.status = request.error != ReturnCode::ok ? request.error : ReturnCode::cmd_unknown;
    return out;
  }
  // Whatever moves the hand next moves it as the host set it up, not as the last grasp did.
  switch (*request.command) {
    case Command::m:
    case Command::con:
    case Command::v:
    case Command::tvav: restore_after_grasp(); break;
    default: break;
  }
  const Sdh2Identity& id = config_.identity;
  const Command command = *request.command;
  const bool writes = request.value_count > 0;

  auto measured = [&](const auto& values) {
    if (is_axis_request(request)) {
      out.values[0] = as_number(values[static_cast<std::size_t>(request.axis)]);
      out.value_count = 1;
    } else {
      for (std::size_t i = 0; i < values.size(); ++i) out.values[i] = as_number(values[i]);
      out.value_count = values.size();
    }
    return out;
  };
  auto read_only = [&](const auto& values) {
    if (!writes) return measured(values);
    out.status = ReturnCode::no_params_expected;
    return out;
  };
  auto text = [&](std::string_view value) {
    if (writes || is_axis_request(request)) {
      out.status = writes ? ReturnCode::no_params_expected : ReturnCode::cmd_format_error;
    } else {
      out.text = value;
    }
    return out;
  };
  // A setting whose write is answered with a measurement (tpap, tvav).
  auto set_then_read = [&](AxisValues& target, const AxisValues& min, const AxisValues& max, auto measure) {
    if (writes) {
      const Answer written = setting(request, target, min, max);
      if (written.status != ReturnCode::ok) return written;
    }
    return measured(measure());
  };
  auto mode = [&](auto& current, int highest) {
    if (writes) {
      const double value = request.values[0];
      // A binary write always carries the fixed 7 floats; the mode is the first.
      const bool one_value = request.encoding == Encoding::binary || request.value_count == 1;
      if (!one_value || is_axis_request(request)) {
        out.status = ReturnCode::cmd_format_error;
        return out;
      }
      if (value != std::floor(value) || value < 0 || value > highest) {
        out.status = ReturnCode::range_error;
        return out;
      }
      current = static_cast<std::remove_reference_t<decltype(current)>>(static_cast<int>(value));
      apply(command);
    }
    out.values[0] = as_number(current);
    out.value_count = 1;
    return out;
  };

  switch (command) {
    case Command::ver: return text(id.version);
    case Command::ver_date: return text(id.version_date);
    case Command::id: return text(id.id);
    case Command::sn: return text(id.serial_number);
    case Command::soc: return text(id.soc);
    case Command::soc_date: return text(id.soc_date);
    case Command::numaxis: return read_only(std::array<double, 1>{static_cast<double>(kAxisCount)});
    case Command::vlim: return read_only(id.velocity_limits_deg_s);
    case Command::alim: return read_only(id.acceleration_limits_deg_s2);
    case Command::p_min: return read_only(id.min_angles_deg);
    case Command::p_max: return read_only(id.max_angles_deg);
    case Command::pos: return read_only(plant_.actual_angles_deg());
    case Command::vel: return read_only(plant_.actual_velocities_deg_s());
    case Command::rvel: return read_only(plant_.reference_velocities_deg_s());
    case Command::state: return read_only(plant_.axis_states());
    case Command::temp: return read_only(plant_.temperatures_c());
    case Command::con: {
      const sdh2::Controller before = controller_;
      const Answer reply = mode(controller_, 2);
      if (controller_ != before) take_controller_defaults();
      return reply;
    }
    case Command::vp: return mode(profile_, 1);
    case Command::p: return setting(request, targets_.angles_deg, id.min_angles_deg, id.max_angles_deg);
    case Command::v:
      return setting(request, targets_.velocities_deg_s, negated(id.velocity_limits_deg_s), id.velocity_limits_deg_s);
    case Command::a: return setting(request, targets_.accelerations_deg_s2, kZeros, id.acceleration_limits_deg_s2);
    case Command::power: return setting(request, targets_.power, kZeros, kOnes);
    case Command::ilim: return setting(request, targets_.current_limits_a, kZeros, kOnes);
    case Command::igrip: return setting(request, targets_.grip_currents_a, kZeros, kOnes);
    case Command::ihold: return setting(request, targets_.hold_currents_a, kZeros, kOnes);
    case Command::tpap:
      return set_then_read(targets_.angles_deg, id.min_angles_deg, id.max_angles_deg,
                           [this] { return plant_.actual_angles_deg(); });
    case Command::tvav:
      return set_then_read(targets_.velocities_deg_s, negated(id.velocity_limits_deg_s), id.velocity_limits_deg_s,
                           [this] { return plant_.actual_velocities_deg_s(); });
    case Command::m:
      if (writes || is_axis_request(request)) {
        out.status = ReturnCode::no_params_expected;
        return out;
      }
      // The firmware enables every axis for the move (0.0.3.1 on silently; older ones printed
      // "@Enabling all axis", a line today's library would take for the reply): every client's
      // close powers the axes off, and the next program's moves must still move.
      targets_.power = kOnes;
      apply(Command::power);
      out.values[0] = plant_.start_move();
      if (config_.reported_move_duration_s) out.values[0] = *config_.reported_move_duration_s;
      out.value_count = 1;
      ++counters_.moves;
      return out;
    case Command::stop:
      if (writes || is_axis_request(request)) {
        out.status = ReturnCode::no_params_expected;
        return out;
      }
      plant_.stop();
      // In the velocity modes the axes stay at rest: their target velocities are 0 now.
      if (controller_ != sdh2::Controller::pose) targets_.velocities_deg_s = kZeros;
      return out;
    default:
      // Known to the firmware, but nothing this emulator models (grasps, homing, PID, demo, …).
      out.status = ReturnCode::feature_not_supported;
      return out;
  }
}

Sdh2Server::Answer Sdh2Server::select_grasp(const ReceivedRequest& request, double now_s) {
  Answer out;
  if (request.encoding != Encoding::ascii || is_axis_request(request) || request.value_count != 1) {
    out.status = ReturnCode::cmd_format_error;
    return out;
  }
  const double id = request.values[0];
  if (id != std::floor(id) || id < 0 || id >= static_cast<double>(config_.grasps.size())) {
    out.status = ReturnCode::range_error;
    return out;
  }
  grasp_ = static_cast<std::size_t>(id);
  const Sdh2Grasp& grasp = config_.grasps[grasp_];
  // The base to the grasp's rotation, the fingers to its pose at the last close ratio, at the
  // host's velocities.
  AxisValues angles{};
  for (std::size_t i = 1; i < kAxisCount; ++i)
    angles[i] = grasp.open_deg[i] + close_ratio_ * (grasp.closed_deg[i] - grasp.open_deg[i]);
  angles[0] = grasp.base_deg;
  AxisFlags all{};
  all.fill(true);
  out.delay_s = start_grasp_move(angles, targets_.velocities_deg_s, all, true, now_s);
  out.values[0] = out.delay_s;
  out.values[1] = static_cast<double>(grasp_);
  out.value_count = 2;
  return out;
}

Sdh2Server::Answer Sdh2Server::grip(const ReceivedRequest& request, double now_s) {
  Answer out;
  if (request.encoding != Encoding::ascii || is_axis_request(request) || request.value_count != 2) {
    out.status = ReturnCode::cmd_format_error;
    return out;
  }
  const double close = request.values[0];
  const double velocity = request.values[1];
  // The library checks close in [0, 1] and velocity in (0, 100] °/s before it sends.
  if (close < 0.0 || close > 1.0 || !(velocity > 0.0) || velocity > 100.0) {
    out.status = ReturnCode::range_error;
    return out;
  }
  close_ratio_ = close;
  const Sdh2Grasp& grasp = config_.grasps[grasp_];
  AxisValues angles = plant_.actual_angles_deg();  // the base stays where it is
  angles[0] = std::clamp(angles[0], config_.identity.min_angles_deg[0], config_.identity.max_angles_deg[0]);
  AxisValues velocities{};
  AxisFlags fingers{};
  for (std::size_t i = 0; i < kAxisCount; ++i) {
    velocities[i] = std::min(velocity, config_.identity.velocity_limits_deg_s[i]);
    if (i == 0) continue;
    angles[i] = grasp.open_deg[i] + close * (grasp.closed_deg[i] - grasp.open_deg[i]);
    fingers[i] = true;  // "@Enabling finger axis"
  }
  out.delay_s = start_grasp_move(angles, velocities, fingers, false, now_s);
  out.values[0] = out.delay_s;
  out.values[1] = close;
  out.value_count = 2;
  return out;
}

double Sdh2Server::start_grasp_move(const AxisValues& angles_deg, const AxisValues& velocities_deg_s,
                                    const AxisFlags& moving, bool disable_base, double now_s) {
  const Sdh2Identity& id = config_.identity;
  AxisValues currents = targets_.current_limits_a;
  for (std::size_t i = 0; i < kAxisCount; ++i) {
    if (!moving[i]) continue;
    targets_.power[i] = 1.0;
    currents[i] = targets_.grip_currents_a[i];
  }
  apply(Command::power);
  plant_.set_current_limits_a(currents);
  AxisValues clamped{};
  for (std::size_t i = 0; i < kAxisCount; ++i)
    clamped[i] = std::clamp(angles_deg[i], id.min_angles_deg[i], id.max_angles_deg[i]);
  // The pose controller's move, whatever controller the host selected.
  plant_.set_controller(sdh2::Controller::pose);
  plant_.set_target_velocities_deg_s(velocities_deg_s);
  plant_.set_target_angles_deg(clamped);
  const double duration_s = plant_.start_move();
  ++counters_.moves;
  grasp_end_ = {true, now_s + duration_s, disable_base};
  return duration_s;
}

void Sdh2Server::finish_grasp() {
  // "@Setting current limit to" the hold currents: they replace the host's moving currents.
  for (std::size_t i = 0; i < kAxisCount; ++i) {
    if (targets_.power[i] != 0.0) targets_.current_limits_a[i] = targets_.hold_currents_a[i];
  }
  if (grasp_end_.disable_base) targets_.power[0] = 0.0;
  grasp_end_ = {};
  for (const Command command : {Command::ilim, Command::power}) apply(command);
  // The host's targets and velocities go back to the plant before the next move, not now: the
  // physics may run behind the clock, and retargeting a move still under way would turn it.
  grasp_in_plant_ = true;
}

void Sdh2Server::restore_after_grasp() {
  if (!grasp_in_plant_) return;
  grasp_in_plant_ = false;
  for (const Command command : {Command::con, Command::v, Command::a, Command::p}) apply(command);
}

void Sdh2Server::take_controller_defaults() {
  // Firmware 0.0.2.7 and later (SDHLibrary-CPP's SetController()): the pose controller starts
  // with the default velocities (40 °/s) and accelerations (100 °/s²) and targets of 0°; the
  // velocity controllers with velocities of 0, so that nothing runs until `v` says so, and the
  // ramp's with the default accelerations. The emulator resets them only when the controller
  // changes: the library does not say whether selecting the current one again resets them.
  switch (controller_) {
    case sdh2::Controller::pose:
      targets_.velocities_deg_s = config_.initial_velocities_deg_s;
      targets_.accelerations_deg_s2 = config_.initial_accelerations_deg_s2;
      for (std::size_t i = 0; i < kAxisCount; ++i) {
        targets_.angles_deg[i] =
            std::clamp(0.0, config_.identity.min_angles_deg[i], config_.identity.max_angles_deg[i]);
      }
      break;
    case sdh2::Controller::velocity: targets_.velocities_deg_s = kZeros; break;
    case sdh2::Controller::velocity_acceleration:
      targets_.velocities_deg_s = kZeros;
      targets_.accelerations_deg_s2 = config_.initial_accelerations_deg_s2;
      break;
  }
  for (const Command command : {Command::v, Command::a, Command::p}) apply(command);
}

Sdh2Server::Answer Sdh2Server::setting(const ReceivedRequest& request, AxisValues& target, const AxisValues& min,
                                       const AxisValues& max) {
  Answer out;
  if (request.value_count > 0) {
    AxisValues next = target;
    if (is_axis_request(request)) {
      if (request.value_count != 1) {
        out.status = ReturnCode::cmd_format_error;
        return out;
      }
      next[static_cast<std::size_t>(request.axis)] = request.values[0];
    } else {
      if (request.value_count > kAxisCount) {
        out.status = ReturnCode::cmd_format_error;
        return out;
      }
      const bool zero_others = request.encoding == Encoding::binary && config_.partial_binary_write_zeroes_others;
      for (std::size_t i = 0; i < kAxisCount; ++i) {
        if (i < request.value_count) {
          next[i] = request.values[i];
        } else if (zero_others) {
          next[i] = 0.0;
        }
      }
    }
    // All or nothing: a refused write leaves every axis as it was.
    for (std::size_t i = 0; i < kAxisCount; ++i) {
      if (next[i] < min[i] || next[i] > max[i]) {
        out.status = ReturnCode::range_error;
        return out;
      }
    }
    target = next;
    if (request.command) apply(*request.command);
  }
  if (is_axis_request(request)) {
    out.values[0] = target[static_cast<std::size_t>(request.axis)];
    out.value_count = 1;
  } else {
    std::copy(target.begin(), target.end(), out.values.begin());
    out.value_count = kAxisCount;
  }
  return out;
}

void Sdh2Server::apply(Command command) {
  switch (command) {
    case Command::p:
    case Command::tpap: plant_.set_target_angles_deg(targets_.angles_deg); break;
    case Command::v:
    case Command::tvav: plant_.set_target_velocities_deg_s(targets_.velocities_deg_s); break;
    case Command::a: plant_.set_target_accelerations_deg_s2(targets_.accelerations_deg_s2); break;
    case Command::ilim: plant_.set_current_limits_a(targets_.current_limits_a); break;
    case Command::con: plant_.set_controller(controller_); break;
    case Command::vp: plant_.set_velocity_profile(profile_); break;
    case Command::power: {
      AxisFlags powered{};
      for (std::size_t i = 0; i < kAxisCount; ++i) powered[i] = targets_.power[i] != 0.0;
      plant_.set_power(powered);
      break;
    }
    default: break;  // igrip and ihold matter only to the grasp commands, which are not modelled
  }
}

void Sdh2Server::queue_reply(const ReceivedRequest& request, const Answer& reply, double now_s) {
  std::array<std::uint8_t, 256> bytes{};
  std::size_t size = 0;
  const Command command = request.command.value_or(Command::ver);
  if (request.encoding == Encoding::binary) {
    // A binary reply carries at most the 7 floats of its fixed layout; a refusal carries none.
    const std::size_t count = reply.status == ReturnCode::ok ? std::min(reply.value_count, kAxisCount) : 0;
    size = sdh2::encode_binary_response(bytes, command, reply.status, std::span(reply.values).first(count),
                                        config_.binary_crc);
  } else if (reply.status != ReturnCode::ok) {
    size = sdh2::encode_error_reply(bytes, reply.status);
  } else if (!reply.text.empty()) {
    size = sdh2::encode_ascii_text_reply(bytes, command, reply.text);
  } else if (is_axis_request(request)) {
    size = sdh2::encode_ascii_axis_reply(bytes, command, static_cast<std::uint8_t>(request.axis), reply.values[0]);
  } else {
    size = sdh2::encode_ascii_reply(bytes, command, std::span(reply.values).first(reply.value_count));
  }
  const double due_s = std::max(now_s, last_due_s_) + reply.delay_s + config_.reply_latency_s;
  if (size == 0 || !replies_.push(std::span(bytes).first(size), due_s)) {
    ++counters_.dropped_replies;
    return;
  }
  last_due_s_ = due_s;
  ++counters_.replies;
}

}  // namespace sdh::sim
