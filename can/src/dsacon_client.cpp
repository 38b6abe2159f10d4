// SPDX-License-Identifier: Apache-2.0
#include "sdh/link/dsacon_client.hpp"

#include <algorithm>
#include <limits>

namespace sdh::dsacon {

const char* client_state_name(ClientState state) {
  switch (state) {
    case ClientState::stopping_push: return "stopping_push";
    case ClientState::flushing: return "flushing";
    case ClientState::querying_controller: return "querying_controller";
    case ClientState::querying_sensor: return "querying_sensor";
    case ClientState::querying_matrices: return "querying_matrices";
    case ClientState::setting_thresholds: return "setting_thresholds";
    case ClientState::starting_acquisition: return "starting_acquisition";
    case ClientState::streaming: return "streaming";
    case ClientState::failed: return "failed";
  }
  return "unknown";
}

const char* client_failure_name(ClientFailure failure) {
  switch (failure) {
    case ClientFailure::none: return "none";
    case ClientFailure::no_reply: return "no_reply";
    case ClientFailure::error_reply: return "error_reply";
    case ClientFailure::bad_reply: return "bad_reply";
    case ClientFailure::unsupported_sensor: return "unsupported_sensor";
  }
  return "unknown";
}

Client::Client(const ClientConfig& config) : config_(config) {}

void Client::restart() {
  started_ = false;
  has_frame_ = false;
}

double Client::frame_age_s(double now_s) const {
  return has_frame_ ? now_s - frame_received_s_ : std::numeric_limits<double>::infinity();
}

bool Client::awaiting_reply() const {
  return state_ != ClientState::flushing && state_ != ClientState::streaming && state_ != ClientState::failed;
}

void Client::begin(double now_s) {
  started_ = true;
  failure_ = ClientFailure::none;
  layout_ = SensorLayout{};
  parser_.reset();
  state_ = ClientState::stopping_push;
  send_request(request_stop_acquisition(), Command::configure_acquisition, now_s, config_.stop_reply_timeout_s,
               config_.stop_retries);
}

void Client::send_request(const RequestPacket& request, Command reply_command, double now_s, double timeout_s,
                          int retries) {
  // A new request follows the reply to the previous one, so the previous one has left the queue.
  request_ = request;
  request_sent_bytes_ = 0;
  reply_command_ = reply_command;
  reply_timeout_s_ = timeout_s;
  reply_deadline_s_ = now_s + timeout_s;
  retries_left_ = retries;
  pending_left_ = config_.max_pending_replies;
}

void Client::attempt_failed(double now_s, ClientFailure reason) {
  if (retries_left_ <= 0) {
    fail(reason);
    return;
  }
  --retries_left_;
  ++counters_.retries;
  // The same packet again; if it has not fully left yet, the rest still completes it.
  if (request_sent_bytes_ == request_.size) request_sent_bytes_ = 0;
  reply_deadline_s_ = now_s + reply_timeout_s_;
  pending_left_ = config_.max_pending_replies;
}

void Client::fail(ClientFailure reason) {
  failed_in_ = state_;
  failure_ = reason;
  state_ = ClientState::failed;
}

void Client::query_matrix(std::size_t m, double now_s) {
  matrix_ = m;
  send_request(request_matrix_info(static_cast<std::uint8_t>(m)), Command::matrix_info, now_s, config_.reply_timeout_s,
               config_.reply_retries);
}

void Client::set_threshold_or_start(std::size_t m, double now_s) {
  if (config_.thresholds && m < sensor_info_.nb_matrices) {
    state_ = ClientState::setting_thresholds;
    matrix_ = m;
    // Within 0..4095 the request always encodes; a value beyond is the controller's maximum.
    const std::uint16_t value = std::min((*config_.thresholds)[m], kMaxFrameTexelValue);
    send_request(*request_set_threshold({{}, static_cast<std::uint8_t>(m), value}), Command::set_threshold, now_s,
                 config_.reply_timeout_s, config_.reply_retries);
    return;
  }
  state_ = ClientState::starting_acquisition;
  send_request(request_configure_acquisition(AcquisitionConfig{true, false, config_.rle, config_.frame_rate}),
               Command::configure_acquisition, now_s, config_.reply_timeout_s, config_.reply_retries);
}

void Client::on_frame(std::span<const std::uint8_t> payload, double now_s) {
  if (state_ != ClientState::streaming) {
    ++counters_.skipped_frames;
    return;
  }
  const std::size_t spare = 1 - latest_;
  const FrameError error = decode_frame(payload, layout_, frames_[spare]);
  if (error != FrameError::none) {
    ++counters_.invalid_frames;
    last_frame_error_ = error;
    return;
  }
  latest_ = spare;
  has_frame_ = true;
  frame_received_s_ = now_s;
  ++counters_.frames;
}

void Client::on_packet(const Packet& packet, double now_s) {
  // Whatever completes while flushing belongs to the input being thrown away.
  if (state_ == ClientState::flushing) return;
  if (packet.command == command_byte(Command::full_frame)) {
    on_frame(packet.payload, now_s);
  } else if (awaiting_reply() && packet.command == command_byte(reply_command_)) {
    on_reply(packet.payload, now_s);
  } else {
    ++counters_.unexpected_packets;
  }
}

void Client::on_reply(std::span<const std::uint8_t> payload, double now_s) {
  const std::optional<std::uint16_t> error_code = reply_error_code(payload);
  if (!error_code) {
    ++counters_.bad_replies;
    attempt_failed(now_s, ClientFailure::bad_reply);
    return;
  }
  if (*error_code == error_code_value(ErrorCode::cmd_pending)) {
    ++counters_.pending_replies;
    if (pending_left_-- > 0) {
      reply_deadline_s_ = now_s + reply_timeout_s_;
    } else {
      attempt_failed(now_s, ClientFailure::no_reply);
    }
    return;
  }
  if (*error_code != error_code_value(ErrorCode::success)) {
    ++counters_.error_replies;
    last_error_code_ = *error_code;
    if (state_ == ClientState::setting_thresholds) {
      // The stream works at the controller's own thresholds, only longer: go on without them.
      ++counters_.threshold_refusals;
      set_threshold_or_start(sensor_info_.nb_matrices, now_s);
      return;
    }
    attempt_failed(now_s, ClientFailure::error_reply);
    return;
  }

  switch (state_) {
    case ClientState::stopping_push:
      if (!decode_acknowledge(payload)) break;
      state_ = ClientState::flushing;
      flush_end_s_ = now_s + config_.flush_s;
      return;
    case ClientState::querying_controller:
      if (const std::optional<ControllerInfo> info = decode_controller_info(payload)) {
        controller_info_ = *info;
        state_ = ClientState::querying_sensor;
        send_request(request_sensor_info(), Command::sensor_info, now_s, config_.reply_timeout_s,
                     config_.reply_retries);
        return;
      }
      break;
    case ClientState::querying_sensor:
      if (const std::optional<SensorInfo> info = decode_sensor_info(payload)) {
        sensor_info_ = *info;
        if (info->nb_matrices == 0 || info->nb_matrices > kMaxMatrices) {
          fail(ClientFailure::unsupported_sensor);
          return;
        }
        state_ = ClientState::querying_matrices;
        query_matrix(0, now_s);
        return;
      }
      break;
    case ClientState::querying_matrices:
      if (const std::optional<MatrixInfo> info = decode_matrix_info(payload)) {
        matrix_infos_[matrix_] = *info;
        if (matrix_ + 1 < sensor_info_.nb_matrices) {
          query_matrix(matrix_ + 1, now_s);
          return;
        }
        std::array<MatrixSize, kMaxMatrices> sizes{};
        for (std::size_t m = 0; m < sensor_info_.nb_matrices; ++m)
          sizes[m] = MatrixSize{matrix_infos_[m].cells_x, matrix_infos_[m].cells_y};
        if (!layout_.assign(std::span<const MatrixSize>(sizes).first(sensor_info_.nb_matrices))) {
          fail(ClientFailure::unsupported_sensor);
          return;
        }
        set_threshold_or_start(0, now_s);
        return;
      }
      break;
    case ClientState::setting_thresholds:
      if (!decode_acknowledge(payload)) break;
      set_threshold_or_start(matrix_ + 1, now_s);
      return;
    case ClientState::starting_acquisition:
      if (!decode_acknowledge(payload)) break;
      state_ = ClientState::streaming;
      return;
    case ClientState::flushing:
    case ClientState::streaming:
    case ClientState::failed: return;  // awaiting_reply() kept these out
  }
  ++counters_.bad_replies;
  attempt_failed(now_s, ClientFailure::bad_reply);
}

void Client::poll(double now_s, link::ByteChannel& channel) {
  if (!started_) begin(now_s);

  std::array<std::uint8_t, 512> chunk{};
  std::size_t received_bytes = 0;
  while (received_bytes < config_.max_receive_bytes_per_poll) {
    const std::size_t want = std::min(chunk.size(), config_.max_receive_bytes_per_poll - received_bytes);
    const std::size_t n = channel.receive(std::span(chunk).first(want));
    if (n == 0) break;
    received_bytes += n;
    const std::span<const std::uint8_t> bytes(chunk.data(), n);
    if (state_ == ClientState::flushing) {
      counters_.flushed_bytes += n;
    } else {
      parser_.feed(bytes, [&](const Packet& packet) { on_packet(packet, now_s); });
    }
  }

  if (state_ == ClientState::flushing && now_s >= flush_end_s_) {
    // Drop whatever partial packet the parser was holding from before the flush.
    parser_.reset();
    state_ = ClientState::querying_controller;
    send_request(request_controller_info(), Command::controller_info, now_s, config_.reply_timeout_s,
                 config_.reply_retries);
  } else if (awaiting_reply() && now_s >= reply_deadline_s_) {
    // The reply may sit behind a damaged packet whose declared length never came: give that up
    // first, so that a reply already here is not asked for twice.
    parser_.drain([&](const Packet& packet) { on_packet(packet, now_s); });
    if (awaiting_reply() && now_s >= reply_deadline_s_) {
      ++counters_.timeouts;
      attempt_failed(now_s, ClientFailure::no_reply);
    }
  }

  if (awaiting_reply() && request_sent_bytes_ < request_.size)
    request_sent_bytes_ += channel.send(request_.view().subspan(request_sent_bytes_));
}

}  // namespace sdh::dsacon
