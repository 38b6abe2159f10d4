// SPDX-License-Identifier: Apache-2.0
#pragma once
// The host side of the DSACON32m link: brings the controller up the way Schunk's library does,
// then keeps the latest tactile frame. Non-blocking, driven by the caller's tick; no allocation,
// no exceptions.
//
// Bring-up: stop push mode (retried: the controller ignores commands for ~8 s after power-up,
// during which it sends ESC[5n three times, skipped as garbage), flush the input, query the
// controller info, the sensor info and each matrix's info, set each matrix's threshold when
// configured to, then start push-mode acquisition. While
// waiting for a reply, pushed frames that interleave are skipped; E_CMD_PENDING restarts the
// reply timeout; a missing, erroneous or malformed reply is retried a bounded number of times.
// A failure stops the client until restart().

#include "sdh/link/byte_channel.hpp"
#include "sdh/link/dsacon_codes.hpp"
#include "sdh/link/dsacon_commands.hpp"
#include "sdh/link/dsacon_frame.hpp"
#include "sdh/link/dsacon_info.hpp"
#include "sdh/link/dsacon_packet.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>

namespace sdh::dsacon {

struct ClientConfig {
  /// Per try of stopping push mode: 4 tries of 3 s outlast the controller's 8 s boot (library).
  double stop_reply_timeout_s = 3.0;
  int stop_retries = 3;
  /// Input discarded after push mode stopped: frames already on their way, boot messages.
  double flush_s = 1.0;
  /// Per try of every other request (the library's read timeout).
  double reply_timeout_s = 1.0;
  int reply_retries = 3;
  /// E_CMD_PENDING replies accepted per try before the try counts as failed.
  int max_pending_replies = 8;
  /// Any rate above 0 makes the controller push at its highest rate.
  std::uint16_t frame_rate = 1;
  bool rle = true;
  /// Each matrix's threshold (0..4095; texels below it read 0 on the controller), set before
  /// acquisition starts when given; matrices beyond the sensor's are not written. Written
  /// non-persistently: the configuration memory takes about 100,000 writes, and a bring-up
  /// follows every power-up, which restores the factory values. A controller that refuses one
  /// (firmware without the command) is left at its own, and the bring-up goes on.
  std::optional<std::array<std::uint16_t, kMaxMatrices>> thresholds{};
  /// Received bytes handled per poll, so that a flooding peer cannot stall the caller's tick.
  std::size_t max_receive_bytes_per_poll = 8192;
};

enum class ClientState : std::uint8_t {
  stopping_push,
  flushing,
  querying_controller,
  querying_sensor,
  querying_matrices,
  setting_thresholds,
  starting_acquisition,
  streaming,
  failed,
};

enum class ClientFailure : std::uint8_t {
  none,
  no_reply,            ///< every try timed out (or stayed pending)
  error_reply,         ///< the last try was answered with an error code (last_error_code())
  bad_reply,           ///< the last try was answered with a payload of the wrong length
  unsupported_sensor,  ///< no matrices, more than kMaxMatrices, or more than kMaxTexels texels
};

const char* client_state_name(ClientState state);
const char* client_failure_name(ClientFailure failure);

struct ClientCounters {
  std::uint64_t frames = 0;              ///< decoded while streaming
  std::uint64_t invalid_frames = 0;      ///< rejected by decode_frame while streaming (last_frame_error())
  std::uint64_t skipped_frames = 0;      ///< pushed frames that arrived during bring-up
  std::uint64_t unexpected_packets = 0;  ///< replies to no outstanding request
  std::uint64_t timeouts = 0;
  std::uint64_t retries = 0;
  std::uint64_t pending_replies = 0;
  std::uint64_t error_replies = 0;  ///< error codes other than E_CMD_PENDING
  std::uint64_t bad_replies = 0;    ///< the awaited command with a payload of the wrong length
  std::uint64_t flushed_bytes = 0;
  std::uint64_t threshold_refusals = 0;  ///< threshold writes answered with an error: left unset
};

class Client {
 public:
  explicit Client(const ClientConfig& config = {});

  /// One tick: handles what `channel` received (at most max_receive_bytes_per_poll), runs the
  /// timers and sends what is due. `now_s` is a monotonic clock. The caller services the channel.
  void poll(double now_s, link::ByteChannel& channel);

  /// Begins the bring-up again at the next poll; forgets the frame, keeps the counters.
  void restart();

  ClientState state() const { return state_; }
  ClientFailure failure() const { return failure_; }
  /// The state the client was in when it failed.
  ClientState failed_in() const { return failed_in_; }
  /// The last error code other than E_SUCCESS and E_CMD_PENDING the controller replied with.
  std::uint16_t last_error_code() const { return last_error_code_; }

  /// Valid once the bring-up has passed the corresponding query.
  const ControllerInfo& controller_info() const { return controller_info_; }
  const SensorInfo& sensor_info() const { return sensor_info_; }
  /// `m` below sensor_info().nb_matrices and kMaxMatrices.
  const MatrixInfo& matrix_info(std::size_t m) const { return matrix_infos_[m]; }
  /// The SDH2's until the matrix infos have been read, then theirs.
  const SensorLayout& layout() const { return layout_; }

  /// The latest good frame received while streaming, or nullptr.
  const TactileFrame* latest_frame() const { return has_frame_ ? &frames_[latest_] : nullptr; }
  /// When (poll's clock) the latest frame arrived; meaningful with a frame.
  double frame_received_s() const { return frame_received_s_; }
  /// now_s minus frame_received_s(), or +infinity without a frame.
  double frame_age_s(double now_s) const;
  FrameError last_frame_error() const { return last_frame_error_; }

  const ClientCounters& counters() const { return counters_; }
  const ParserCounters& parser_counters() const { return parser_.counters(); }

 private:
  void begin(double now_s);
  void send_request(const RequestPacket& request, Command reply_command, double now_s, double timeout_s, int retries);
  void attempt_failed(double now_s, ClientFailure reason);
  void fail(ClientFailure reason);
  void on_packet(const Packet& packet, double now_s);
  void on_reply(std::span<const std::uint8_t> payload, double now_s);
  void on_frame(std::span<const std::uint8_t> payload, double now_s);
  void query_matrix(std::size_t m, double now_s);
  /// Sets matrix m's threshold, or starts acquisition once there is none left to set.
  void set_threshold_or_start(std::size_t m, double now_s);
  bool awaiting_reply() const;

  ClientConfig config_;
  PacketParser parser_;
  ClientState state_ = ClientState::stopping_push;
  bool started_ = false;
  ClientFailure failure_ = ClientFailure::none;
  ClientState failed_in_ = ClientState::stopping_push;
  std::uint16_t last_error_code_ = 0;

  RequestPacket request_{};
  std::size_t request_sent_bytes_ = 0;
  Command reply_command_ = Command::configure_acquisition;
  double reply_deadline_s_ = 0.0;
  double reply_timeout_s_ = 0.0;
  int retries_left_ = 0;
  int pending_left_ = 0;
  double flush_end_s_ = 0.0;

  ControllerInfo controller_info_{};
  SensorInfo sensor_info_{};
  std::array<MatrixInfo, kMaxMatrices> matrix_infos_{};
  std::size_t matrix_ = 0;  ///< the matrix being queried or whose threshold is being set
  SensorLayout layout_{};

  // Two frames: a new one is decoded into the spare so that a damaged frame never overwrites the
  // latest good one.
  std::array<TactileFrame, 2> frames_{};
  std::size_t latest_ = 0;
  bool has_frame_ = false;
  double frame_received_s_ = 0.0;
  FrameError last_frame_error_ = FrameError::none;

  ClientCounters counters_{};
};

}  // namespace sdh::dsacon
