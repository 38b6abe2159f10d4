// SPDX-License-Identifier: Apache-2.0
#include "bus_decoder.hpp"

#include "sdh/link/can_stream.hpp"
#include "sdh/link/dsacon_codes.hpp"
#include "sdh/link/dsacon_commands.hpp"
#include "sdh/link/dsacon_info.hpp"

#include <algorithm>
#include <cctype>
#include <sstream>

namespace sdh::tools {

namespace {

std::string upper(const char* name) {
  std::string s(name);
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

void append_values(std::ostringstream& s, const double* values, int count) {
  s << " [";
  for (int i = 0; i < count; ++i) s << (i ? ", " : "") << values[i];
  s << "]";
}

template <class Parser>
void feed_frame(Parser& parser, const link::CanFrame& frame) {
  parser.feed(std::span(frame.data).first(std::min<std::size_t>(frame.length, 8)));
}

/// Contact texels above the library's threshold of 10 counts, per matrix, and the peak.
std::string describe_frame(const dsacon::TactileFrame& frame, const dsacon::SensorLayout& layout) {
  std::ostringstream s;
  s << "frame t=" << frame.timestamp_ms << " ms " << ((frame.flags & 1) ? "rle" : "raw");
  bool any = false;
  for (std::size_t m = 0; m < layout.matrix_count(); ++m) {
    const auto texels = dsacon::matrix_texels(frame, layout, m);
    const auto touched = std::count_if(texels.begin(), texels.end(), [](std::uint16_t v) { return v > 10; });
    if (touched == 0) continue;
    s << (any ? "," : ":") << " matrix " << m << " (finger " << m / 2 << (m % 2 ? " distal" : " proximal") << ") "
      << touched << " texels, peak " << *std::max_element(texels.begin(), texels.end());
    any = true;
  }
  if (!any) s << ": no contact";
  return s.str();
}

}  // namespace

void BusDecoder::add(const LoggedFrame& logged, std::vector<DecodedMessage>& out) {
  const link::CanFrame& f = logged.frame;
  if (logged.extended || logged.remote) {
    ++other_frames_;
    return;
  }
  if (f.id == joints_.host_to_hand) {
    feed_frame(joint_requests_, f);
    requests_to_hand(logged.time_s, out);
  } else if (f.id == joints_.hand_to_host) {
    feed_frame(joint_replies_, f);
    replies_to_host(logged.time_s, out);
  } else if (f.id == tactile_.host_to_hand) {
    tactile_requests_.push(std::span(f.data).first(f.length));
    tactile_packets(logged.time_s, false, out);
  } else if (f.id == tactile_.hand_to_host) {
    tactile_replies_.push(std::span(f.data).first(f.length));
    tactile_packets(logged.time_s, true, out);
  } else {
    ++other_frames_;
  }
}

void BusDecoder::requests_to_hand(double t, std::vector<DecodedMessage>& out) {
  sdh2::ReceivedRequest r;
  while (joint_requests_.next(r)) {
    std::ostringstream s;
    s << (r.encoding == sdh2::Encoding::binary ? "binary " : "ascii ");
    if (!r.command) {
      s << "(not a command)";
    } else {
      s << sdh2::to_string(*r.command);
      if (r.axis != sdh2::kAllAxes) s << "(" << int(r.axis) << ")";
      if (r.value_count > 0) append_values(s, r.values.data(), r.value_count);
    }
    if (r.error != sdh2::ReturnCode::ok)
      s << " -> the hand answers E" << int(r.error) << " " << sdh2::to_string(r.error);
    out.push_back({t, "host>hand", s.str()});
  }
}

void BusDecoder::replies_to_host(double t, std::vector<DecodedMessage>& out) {
  sdh2::Reply r;
  while (joint_replies_.next(r)) {
    std::ostringstream s;
    switch (r.kind) {
      case sdh2::ReplyKind::binary:
        s << "binary " << sdh2::to_string(r.command) << " " << sdh2::to_string(r.status);
        append_values(s, r.values.data(), r.value_count);
        break;
      case sdh2::ReplyKind::ascii:
        s << upper(sdh2::to_string(r.command));
        if (r.axis != sdh2::kAllAxes) s << "(" << int(r.axis) << ")";
        if (!r.text_view().empty()) s << "=" << r.text_view();
        break;
      case sdh2::ReplyKind::error: s << "E" << int(r.status) << " " << sdh2::to_string(r.status); break;
    }
    out.push_back({t, "hand>host", s.str()});
  }
}

void BusDecoder::tactile_packets(double t, bool to_host, std::vector<DecodedMessage>& out) {
  dsacon::PacketParser& parser = to_host ? tactile_replies_ : tactile_requests_;
  while (const auto packet = parser.next()) {
    std::ostringstream s;
    const auto command = static_cast<dsacon::Command>(packet->command);
    const auto payload = packet->payload;
    if (to_host && command == dsacon::Command::full_frame) {
      ++tactile_frames_;
      const dsacon::FrameError error = dsacon::decode_frame(payload, layout_, frame_);
      if (error == dsacon::FrameError::none) {
        s << describe_frame(frame_, layout_);
      } else {
        ++invalid_tactile_frames_;
        s << "invalid frame: " << dsacon::frame_error_name(error);
      }
    } else {
      s << dsacon::command_name(packet->command);
      if (to_host) {
        if (payload.size() >= 2)
          s << " " << dsacon::error_code_name(static_cast<std::uint16_t>(payload[0] | payload[1] << 8));
        if (command == dsacon::Command::controller_info) {
          if (const auto info = dsacon::decode_controller_info(payload)) {
            s << " serial " << info->serial_no << " sw " << info->sw_version << " status 0x" << std::hex
              << int(info->status_flags) << std::dec;
          }
        } else if (command == dsacon::Command::sensor_info) {
          if (const auto info = dsacon::decode_sensor_info(payload)) s << " matrices " << info->nb_matrices;
        } else if (command == dsacon::Command::matrix_info) {
          if (const auto info = dsacon::decode_matrix_info(payload)) {
            s << " " << info->cells_x << "x" << info->cells_y << " texels of " << info->texel_width_mm << "x"
              << info->texel_height_mm << " mm";
          }
        }
      } else if (command == dsacon::Command::configure_acquisition) {
        if (const auto c = dsacon::decode_configure_acquisition(payload)) {
          s << (c->acquire ? " on" : " off") << (c->rle ? " rle" : " raw") << (c->single_shot ? " single-shot" : "")
            << " rate " << c->rate;
        }
      } else if (const auto matrix = dsacon::decode_matrix_number(payload)) {
        s << " matrix " << int(*matrix);
      }
    }
    out.push_back({t, to_host ? "tactile>host" : "host>tactile", s.str()});
  }
}

std::vector<std::string> BusDecoder::summary() const {
  const sdh2::RequestCounters q = joint_requests_.counters();
  const sdh2::ReplyCounters r = joint_replies_.counters();
  const dsacon::ParserCounters& tq = tactile_requests_.counters();
  const dsacon::ParserCounters& tr = tactile_replies_.counters();
  std::ostringstream a, b, c, d, e;
  a << "host>hand:    " << q.ascii_requests << " ascii and " << q.binary_requests << " binary requests, "
    << q.unknown_commands + q.malformed_requests + q.non_finite_requests << " refused, " << q.frames.garbage_bytes
    << " garbage bytes";
  b << "hand>host:    " << r.ascii_replies << " ascii and " << r.binary_replies << " binary replies, "
    << r.error_replies << " errors, " << r.debug_lines << " debug lines, "
    << r.malformed_lines + r.unknown_names + r.bad_number_lines << " bad lines, " << r.frames.garbage_bytes
    << " garbage bytes";
  c << "host>tactile: " << tq.packets << " packets, " << tq.crc_errors << " CRC errors, " << tq.garbage_bytes
    << " garbage bytes";
  d << "tactile>host: " << tr.packets << " packets (" << tactile_frames_ << " frames, " << invalid_tactile_frames_
    << " invalid), " << tr.crc_errors << " CRC errors, " << tr.garbage_bytes << " garbage bytes";
  e << "other frames: " << other_frames_;
  return {a.str(), b.str(), c.str(), d.str(), e.str()};
}

}  // namespace sdh::tools
