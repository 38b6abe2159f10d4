// SPDX-License-Identifier: Apache-2.0
#include "sdh/sim/dsacon_server.hpp"

#include "sdh/link/dsacon_codes.hpp"
#include "sdh/link/dsacon_commands.hpp"

#include <algorithm>

namespace sdh::sim {

using dsacon::Command;
using dsacon::ErrorCode;

namespace {

constexpr std::array<std::uint8_t, 4> kDeviceStatusRequest{0x1B, '[', '5', 'n'};  // ESC[5n
constexpr int kPowerUpEscapes = 3;
/// bit 1 of a sensitivity reading's adjust flags: the user may change it.
constexpr std::uint8_t kSensitivityAdjustable = 1u << 1;

}  // namespace

DsaconServer::DsaconServer(const TactilePlant& plant, const DsaconServerConfig& config)
    : plant_(plant), config_(config), drop_random_(config.frame_drop_seed) {
  sensitivity_.fill(config_.factory_sensitivity);
  threshold_.fill(config_.factory_threshold);
}

void DsaconServer::poll(double now_s, link::ByteChannel& channel) {
  if (!powered_) power_up(now_s);
  while (escapes_sent_ < kPowerUpEscapes && now_s >= power_up_s_ + escapes_sent_ * config_.escape_interval_s) {
    out_.push(kDeviceStatusRequest, now_s);
    ++escapes_sent_;
  }
  booted_ = now_s >= power_up_s_ + config_.boot_delay_s;

  std::array<std::uint8_t, 256> chunk{};
  const auto on_packet = [&](const dsacon::Packet& packet) { handle(packet, now_s); };
  while (const std::size_t n = channel.receive(chunk)) {
    parser_.feed(std::span<const std::uint8_t>(chunk).first(n), on_packet);
    last_receive_s_ = now_s;
  }
  if (parser_.buffered() > 0 && now_s - last_receive_s_ >= config_.command_gap_timeout_s) parser_.drain(on_packet);

  if ((pushing_ || single_frame_) && now_s >= next_frame_s_) {
    // A frame pushed while nobody is connected is lost, as on a line nobody reads: the next
    // client finds the controller still pushing, not a backlog of old frames ahead of the
    // replies to its first commands (which SDHLibrary-CPP reads past only five frames deep).
    if (channel.connected()) {
      push_frame(now_s);
    } else {
      ++counters_.frames_unheard;
    }
    single_frame_ = false;
    // Keep the rate without drifting, but never try to catch up a backlog after a stall.
    next_frame_s_ = std::max(next_frame_s_ + config_.frame_period_s, now_s);
  }
  out_.release(now_s, channel);
}

void DsaconServer::power_up(double now_s) {
  powered_ = true;
  power_up_s_ = now_s;
  last_due_s_ = now_s;
}

void DsaconServer::handle(const dsacon::Packet& packet, double now_s) {
  if (!booted_) {
    ++counters_.ignored_booting;
    return;
  }
  ++counters_.packets;
  const std::span<const std::uint8_t> payload = packet.payload;
  switch (static_cast<Command>(packet.command)) {
    case Command::controller_info: {
      const auto bytes = dsacon::encode_controller_info(controller_info());
      reply(packet.command, bytes, now_s);
      return;
    }
    case Command::sensor_info: {
      dsacon::SensorInfo info;
      info.nb_matrices = kSdh2Matrices;
      info.serial_no = config_.sensor_serial;
      const auto bytes = dsacon::encode_sensor_info(info);
      reply(packet.command, bytes, now_s);
      return;
    }
    case Command::matrix_info: {
      const std::optional<std::uint8_t> m = dsacon::decode_matrix_number(payload);
      if (!m) return acknowledge(packet.command, ErrorCode::cmd_format_error, now_s);
      if (*m >= kSdh2Matrices) return acknowledge(packet.command, ErrorCode::index_out_of_bounds, now_s);
      const auto bytes = dsacon::encode_matrix_info(matrix_info(*m));
      reply(packet.command, bytes, now_s);
      return;
    }
    case Command::configure_acquisition: return configure(payload, now_s);
    case Command::set_sensitivity: return set_sensitivity(payload, now_s);
    case Command::set_threshold: return set_threshold(payload, now_s);
    case Command::read_sensitivity: {
      const std::optional<std::uint8_t> m = dsacon::decode_matrix_number(payload);
      if (!m) return acknowledge(packet.command, ErrorCode::cmd_format_error, now_s);
      if (*m >= kSdh2Matrices) return acknowledge(packet.command, ErrorCode::index_out_of_bounds, now_s);
      const auto bytes =
          dsacon::encode_sensitivity_info({0, kSensitivityAdjustable, sensitivity_[*m], config_.factory_sensitivity});
      reply(packet.command, bytes, now_s);
      return;
    }
    case Command::read_threshold: {
      const std::optional<std::uint8_t> m = dsacon::decode_matrix_number(payload);
      if (!m) return acknowledge(packet.command, ErrorCode::cmd_format_error, now_s);
      if (*m >= kSdh2Matrices) return acknowledge(packet.command, ErrorCode::index_out_of_bounds, now_s);
      const auto bytes = dsacon::encode_threshold_info({0, threshold_[*m]});
      reply(packet.command, bytes, now_s);
      return;
    }
    case Command::controller_state:
    case Command::controller_features:
    case Command::set_sample_rate:
      // Real commands whose layouts no public source gives: refused rather than guessed.
      return acknowledge(packet.command, ErrorCode::feature_not_supported, now_s);
    default: return acknowledge(packet.command, ErrorCode::cmd_unknown, now_s);
  }
}

void DsaconServer::configure(std::span<const std::uint8_t> payload, double now_s) {
  const std::uint8_t command = dsacon::command_byte(Command::configure_acquisition);
  const std::optional<dsacon::AcquisitionConfig> config = dsacon::decode_configure_acquisition(payload);
  if (!config) return acknowledge(command, ErrorCode::cmd_format_error, now_s);
  rle_ = config->rle;
  // Any rate above 0 means the highest rate; acquisition on with rate 0 (or single shot) asks
  // for one frame; acquisition off stops.
  pushing_ =
      config->acquire && (floods_single_frames(config_.firmware_release) || (!config->single_shot && config->rate > 0));
  single_frame_ = config->acquire && !pushing_;
  acknowledge(command, ErrorCode::success, now_s);
  // The first frame follows the acknowledge.
  next_frame_s_ = last_due_s_;
}

void DsaconServer::set_sensitivity(std::span<const std::uint8_t> payload, double now_s) {
  const std::uint8_t command = dsacon::command_byte(Command::set_sensitivity);
  const std::optional<dsacon::SensitivityRequest> request = dsacon::decode_set_sensitivity(payload);
  if (!request) return acknowledge(command, ErrorCode::cmd_format_error, now_s);
  if (!request->flags.all_matrices && request->matrix >= kSdh2Matrices)
    return acknowledge(command, ErrorCode::index_out_of_bounds, now_s);
  const float value = request->flags.reset_to_factory ? config_.factory_sensitivity : request->sensitivity;
  if (!(value >= 0.0f && value <= 1.0f)) return acknowledge(command, ErrorCode::range_error, now_s);
  if (request->flags.all_matrices) {
    sensitivity_.fill(value);
  } else {
    sensitivity_[request->matrix] = value;
  }
  // The firmware does not answer a persistent write (the library does not wait for one).
  if (!request->flags.persistent) acknowledge(command, ErrorCode::success, now_s);
}

void DsaconServer::set_threshold(std::span<const std::uint8_t> payload, double now_s) {
  const std::uint8_t command = dsacon::command_byte(Command::set_threshold);
  const std::optional<dsacon::ThresholdRequest> request = dsacon::decode_set_threshold(payload);
  if (!request) return acknowledge(command, ErrorCode::cmd_format_error, now_s);
  if (!request->flags.all_matrices && request->matrix >= kSdh2Matrices)
    return acknowledge(command, ErrorCode::index_out_of_bounds, now_s);
  const std::uint16_t value = request->flags.reset_to_factory ? config_.factory_threshold : request->threshold;
  if (value > dsacon::kMaxFrameTexelValue) return acknowledge(command, ErrorCode::range_error, now_s);
  if (request->flags.all_matrices) {
    threshold_.fill(value);
  } else {
    threshold_[request->matrix] = value;
  }
  if (!request->flags.persistent) acknowledge(command, ErrorCode::success, now_s);
}

void DsaconServer::reply(std::uint8_t command, std::span<const std::uint8_t> payload, double now_s) {
  const std::size_t size = dsacon::encode_packet(command, payload, packet_);
  // The controller answers one request after the other.
  const double due_s = std::max(now_s, last_due_s_) + config_.reply_latency_s;
  if (size > 0 && out_.push(std::span(packet_).first(size), due_s)) {
    last_due_s_ = due_s;
    ++counters_.replies;
  }
}

void DsaconServer::acknowledge(std::uint8_t command, ErrorCode code, double now_s) {
  if (code != ErrorCode::success) ++counters_.error_replies;
  const auto bytes = dsacon::encode_acknowledge(dsacon::error_code_value(code));
  reply(command, bytes, now_s);
}

void DsaconServer::push_frame(double now_s) {
  if (config_.frame_blackout.contains(now_s) || drop_random_.chance(config_.frame_drop_probability)) {
    ++counters_.frames_dropped;
    return;
  }
  const std::span<const std::uint16_t, kTexelCount> latest = plant_.latest_texels();
  std::transform(latest.begin(), latest.end(), texels_.begin(),
                 [](std::uint16_t v) { return std::min(v, dsacon::kMaxFrameTexelValue); });
  apply_thresholds();
  const std::size_t payload_size = dsacon::encode_frame(
      plant_.latest_timestamp_ms(), texels_, rle_ ? dsacon::FrameEncoding::rle : dsacon::FrameEncoding::raw, payload_);
  const std::size_t size = dsacon::encode_packet(dsacon::command_byte(Command::full_frame),
                                                 std::span(payload_).first(payload_size), packet_);
  // A frame is due at once, but waits behind any reply queued before it.
  if (size > 0 && out_.push(std::span(packet_).first(size), now_s)) {
    ++counters_.frames_sent;
    counters_.frame_bytes += size;
    counters_.largest_frame_bytes = std::max<std::uint64_t>(counters_.largest_frame_bytes, size);
  } else {
    ++counters_.frames_overrun;
  }
}

void DsaconServer::apply_thresholds() {
  // Texels below their matrix's threshold read 0, as on the real controller: an unloaded pad's
  // noise becomes runs of zeros, which is what lets RLE frames fit a 115200-baud line.
  const dsacon::SensorLayout layout;  // the SDH2's
  for (std::size_t m = 0; m < kSdh2Matrices; ++m) {
    const auto first = texels_.begin() + static_cast<std::ptrdiff_t>(layout.texel_offset(m));
    const auto count = static_cast<std::ptrdiff_t>(layout.size(m).cells_x * layout.size(m).cells_y);
    std::replace_if(
        first, first + count, [&](std::uint16_t v) { return v < threshold_[m]; }, std::uint16_t{0});
  }
}

dsacon::ControllerInfo DsaconServer::controller_info() const {
  dsacon::ControllerInfo info;
  info.serial_no = config_.controller_serial;
  info.sw_version = config_.firmware_release;
  info.status_flags =
      static_cast<std::uint8_t>(dsacon::kStatusOperable | (pushing_ ? dsacon::kStatusAcquisitionRunning : 0));
  info.feature_flags = dsacon::kFeatureCanAvailable;
  return info;
}

dsacon::MatrixInfo DsaconServer::matrix_info(std::size_t matrix) const {
  const dsacon::SensorLayout layout;  // the SDH2's
  dsacon::MatrixInfo info;
  info.texel_width_mm = config_.texel_size_mm;
  info.texel_height_mm = config_.texel_size_mm;
  info.cells_x = layout.size(matrix).cells_x;
  info.cells_y = layout.size(matrix).cells_y;
  info.fullscale = config_.fullscale;
  return info;
}

}  // namespace sdh::sim
