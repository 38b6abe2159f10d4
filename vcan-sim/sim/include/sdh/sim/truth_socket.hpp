// SPDX-License-Identifier: Apache-2.0
#pragma once
// The ground truth's Unix stream socket: sdh-sim listens on a path and sends the truth lines to
// every connected reader. Never blocks: a reader whose socket buffer is full loses whole lines
// (counted), never part of one, so every reader sees well-formed JSON lines and a slow or stuck
// reader costs the others nothing. Used from the truth writer thread only, not thread-safe.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace sdh::sim {

struct TruthSocketCounters {
  std::uint64_t readers_accepted = 0;
  std::uint64_t readers_refused = 0;  ///< beyond kMaxReaders: closed at once
  std::uint64_t readers_gone = 0;     ///< closed by the reader, or failed
  std::uint64_t lines_sent = 0;       ///< one per line per reader
  std::uint64_t lines_dropped = 0;    ///< for a reader whose buffer was full
};

class TruthSocket {
 public:
  static constexpr std::size_t kMaxReaders = 8;

  struct Opened;
  /// Listens on `path`. A socket file left by a process that is gone is replaced; a path where
  /// something else is, or where another process listens, is refused. The error names the path.
  static Opened open(const std::string& path);

  TruthSocket(TruthSocket&& other) noexcept;
  TruthSocket& operator=(TruthSocket&&) = delete;
  TruthSocket(const TruthSocket&) = delete;
  /// Closes every connection and removes the socket file.
  ~TruthSocket();

  /// Waits up to `timeout_ms` for a reader to connect, send, hang up or take the rest of what
  /// it took in part; then accepts the waiting readers, notices the ones that have gone and
  /// sends the rests.
  void wait_and_service(int timeout_ms);

  /// Sends `lines` (one or more whole lines, each ending in '\n') to every reader whose socket
  /// takes them; a reader still holding back the rest of earlier lines loses them (counted).
  /// Lines a socket takes in part are finished before anything else goes to that reader.
  void broadcast(std::string_view lines);

  /// At the end: sends the rests still waiting, giving the readers up to `timeout_ms` in all.
  void finish(int timeout_ms);

  std::size_t readers() const { return readers_.size(); }
  const TruthSocketCounters& counters() const { return counters_; }
  const std::string& path() const { return path_; }

 private:
  struct Reader {
    int fd = -1;
    std::string unsent;  ///< the rest of lines the socket took in part
  };

  TruthSocket(int listen_fd, std::string path) : listen_fd_(listen_fd), path_(std::move(path)) {}
  void accept_waiting();
  /// Reads and discards what a reader sent; false when it has hung up.
  bool drain(Reader& reader);
  /// Sends as much of `bytes` as the socket takes; false when the reader has failed.
  bool send_some(Reader& reader, std::string_view bytes, std::size_t& sent);
  /// Sends as much of the reader's rest as its socket takes; false when the reader has failed.
  bool send_unsent(Reader& reader);
  /// Polls the listening socket and every reader (for room too, where a rest waits).
  void wait(int timeout_ms);
  void close_reader(std::size_t index);

  int listen_fd_ = -1;
  std::string path_;
  std::vector<Reader> readers_;
  TruthSocketCounters counters_{};
};

struct TruthSocket::Opened {
  std::optional<TruthSocket> socket;
  std::string error;
};

}  // namespace sdh::sim
