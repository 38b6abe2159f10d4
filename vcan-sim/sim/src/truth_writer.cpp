// SPDX-License-Identifier: Apache-2.0
#include "sdh/sim/truth_writer.hpp"

#include <chrono>

namespace sdh::sim {

TruthWriter::Opened TruthWriter::open(const std::string& file_path, const std::string& socket_path) {
  std::unique_ptr<TruthWriter> writer(new TruthWriter());
  if (!file_path.empty()) {
    writer->file_.open(file_path);
    if (!writer->file_) return {nullptr, "cannot write the truth file " + file_path};
  }
  if (!socket_path.empty()) {
    TruthSocket::Opened opened = TruthSocket::open(socket_path);
    if (!opened.socket) return {nullptr, opened.error};
    writer->socket_.emplace(std::move(*opened.socket));
  }
  return {std::move(writer), ""};
}

TruthWriter::~TruthWriter() { stop(); }

void TruthWriter::start() {
  if (!thread_.joinable()) thread_ = std::thread([this] { run(); });
}

bool TruthWriter::push(const GroundTruth& truth) {
  if (queue_->try_push(truth)) return true;
  ++counters_.samples_lost;
  return false;
}

void TruthWriter::stop() {
  if (!thread_.joinable()) return;
  stopping_.store(true, std::memory_order_release);
  thread_.join();
}

void TruthWriter::run() {
  for (;;) {
    // Read before the last look at the queue: every sample pushed before stop() is written.
    const bool stopping = stopping_.load(std::memory_order_acquire);
    if (!stopping) {
      if (socket_) {
        socket_->wait_and_service(kWakeEvery_ms);
      } else {
        std::this_thread::sleep_for(std::chrono::milliseconds(kWakeEvery_ms));
      }
    }
    write_queued();
    if (stopping) break;
  }
  // The readers get the rest of the lines they took in part before their connections close.
  if (socket_) socket_->finish(kFinish_ms);
}

void TruthWriter::write_queued() {
  // One write per wake-up: the socket buffers hold more lines sent together than one by one.
  batch_.clear();
  std::uint64_t lines = 0;
  while (const std::optional<GroundTruth> truth = queue_->try_pop()) {
    batch_ += truth_json_line(*truth);
    ++lines;
  }
  if (lines == 0) return;
  counters_.lines_written += lines;
  if (file_.is_open()) {
    // Flushed once per wake-up, so that a reader following the file sees the lines soon.
    if (!file_.write(batch_.data(), static_cast<std::streamsize>(batch_.size())).flush()) {
      counters_.file_lines_lost += lines;
    }
  }
  if (socket_) socket_->broadcast(batch_);
}

}  // namespace sdh::sim
