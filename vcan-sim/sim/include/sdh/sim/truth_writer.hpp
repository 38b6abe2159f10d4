// SPDX-License-Identifier: Apache-2.0
#pragma once
// Ground truth off the paced loop: the loop hands each sample to a fixed-capacity SPSC queue
// (no allocation, no system call, never blocks) and a writer thread formats the JSON lines and
// writes them to the truth file and to the truth socket's readers. A sample that finds the queue
// full (the writer a whole second behind) is lost and counted.

#include "sdh/rt/spsc_queue.hpp"
#include "sdh/sim/truth.hpp"
#include "sdh/sim/truth_socket.hpp"

#include <atomic>
#include <cstdint>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <thread>

namespace sdh::sim {

struct TruthWriterCounters {
  std::uint64_t samples_lost = 0;     ///< the queue was full
  std::uint64_t lines_written = 0;    ///< samples the writer formatted
  std::uint64_t file_lines_lost = 0;  ///< lines not written because the file failed
};

class TruthWriter {
 public:
  /// A second of samples at the highest truth rate (1 kHz).
  static constexpr std::size_t kQueueSamples = 1024;
  /// How long the writer sleeps between looks at the queue (and waits for socket readers).
  static constexpr int kWakeEvery_ms = 5;
  /// At the end, how long readers have to take the rest of lines their sockets took in part.
  static constexpr int kFinish_ms = 200;

  struct Opened;
  /// Opens the file at `file_path` and listens on `socket_path`, each unless empty. The error
  /// names what could not be opened.
  static Opened open(const std::string& file_path, const std::string& socket_path);

  TruthWriter(const TruthWriter&) = delete;
  TruthWriter& operator=(const TruthWriter&) = delete;
  /// Stops the thread if it runs.
  ~TruthWriter();

  /// Starts the writer thread; samples pushed before are written then.
  void start();
  /// The loop's side: queues one sample; false (and counted) when the queue is full.
  bool push(const GroundTruth& truth);
  /// Writes what is still queued and ends the thread. Counters are final after it.
  void stop();

  const TruthWriterCounters& counters() const { return counters_; }
  /// Null without a socket; read after stop().
  const TruthSocket* socket() const { return socket_ ? &*socket_ : nullptr; }

 private:
  TruthWriter() : queue_(std::make_unique<rt::SpscQueue<GroundTruth, kQueueSamples>>()) {}
  void run();
  void write_queued();

  std::unique_ptr<rt::SpscQueue<GroundTruth, kQueueSamples>> queue_;  // ~300 kB: on the heap
  std::string batch_;                                                 ///< the lines of one wake-up
  std::ofstream file_;
  std::optional<TruthSocket> socket_;
  std::thread thread_;
  std::atomic<bool> stopping_{false};
  TruthWriterCounters counters_{};
};

struct TruthWriter::Opened {
  std::unique_ptr<TruthWriter> writer;
  std::string error;
};

}  // namespace sdh::sim
