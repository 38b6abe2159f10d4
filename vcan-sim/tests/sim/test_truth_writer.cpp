// SPDX-License-Identifier: Apache-2.0
// The truth writer thread: what the loop pushes reaches the file and the socket's readers in
// order and whole; a full queue loses samples, counted; stop() writes what is still queued.
#include "sdh/sim/truth_writer.hpp"

#include <catch2/catch.hpp>

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

using namespace sdh::sim;

namespace {

struct TempDir {
  std::string path;
  TempDir() {
    std::string pattern = (std::filesystem::temp_directory_path() / "truth-writer.XXXXXX").string();
    REQUIRE(mkdtemp(pattern.data()) != nullptr);
    path = pattern;
  }
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path, ignored);
  }
};

GroundTruth sample(int i) {
  GroundTruth t;
  t.time_s = 0.02 * i;
  t.object_x_mm = 33.0 + 0.001 * i;
  t.pads[1].contact = i % 2 == 0;
  t.pads[1].normal_force_n = 0.01 * i;
  return t;
}

std::string expected_lines(int from, int to) {
  std::string text;
  for (int i = from; i < to; ++i) text += truth_json_line(sample(i));
  return text;
}

std::string file_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::unique_ptr<TruthWriter> open_writer(const std::string& file, const std::string& socket) {
  TruthWriter::Opened opened = TruthWriter::open(file, socket);
  INFO(opened.error);
  REQUIRE(opened.writer);
  return std::move(opened.writer);
}

int connect_to(const std::string& path) {
  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  std::memcpy(address.sun_path, path.c_str(), path.size() + 1);
  REQUIRE(::connect(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) == 0);
  return fd;
}

/// Reads from `fd` until `bytes` have come or the writer has closed it (at its end).
std::string read_until(int fd, std::size_t bytes) {
  std::string text;
  char buf[65536];
  while (text.size() < bytes) {
    const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
    if (n <= 0) break;
    text.append(buf, static_cast<std::size_t>(n));
  }
  return text;
}

}  // namespace

TEST_CASE("The truth writer writes every sample pushed to the file and to a socket reader") {
  TempDir dir;
  auto writer = open_writer(dir.path + "/truth.jsonl", dir.path + "/truth.sock");
  // Connected before the thread starts: it accepts the reader before it writes the first line.
  const int reader = connect_to(dir.path + "/truth.sock");
  for (int i = 0; i < 200; ++i) REQUIRE(writer->push(sample(i)));
  writer->start();
  const std::string want = expected_lines(0, 200);
  const std::string streamed = read_until(reader, want.size());
  // Pushed while it runs, too: the last of them written by stop().
  for (int i = 200; i < 250; ++i) REQUIRE(writer->push(sample(i)));
  writer->stop();
  ::close(reader);
  CHECK(streamed == want);
  CHECK(file_text(dir.path + "/truth.jsonl") == expected_lines(0, 250));
  CHECK(writer->counters().lines_written == 250);
  CHECK(writer->counters().samples_lost == 0);
  REQUIRE(writer->socket() != nullptr);
  CHECK(writer->socket()->counters().readers_accepted == 1);
  CHECK(writer->socket()->counters().lines_dropped == 0);
}

TEST_CASE("A full truth queue loses the samples that do not fit, counted") {
  TempDir dir;
  auto writer = open_writer(dir.path + "/truth.jsonl", "");
  const int queued = static_cast<int>(TruthWriter::kQueueSamples);
  for (int i = 0; i < queued; ++i) REQUIRE(writer->push(sample(i)));
  for (int i = queued; i < queued + 10; ++i) CHECK_FALSE(writer->push(sample(i)));
  CHECK(writer->counters().samples_lost == 10);
  writer->start();
  writer->stop();
  CHECK(file_text(dir.path + "/truth.jsonl") == expected_lines(0, queued));
  CHECK(writer->socket() == nullptr);
}

TEST_CASE("The truth writer names the file it cannot open") {
  TempDir dir;
  const TruthWriter::Opened opened = TruthWriter::open(dir.path + "/none/truth.jsonl", "");
  CHECK_FALSE(opened.writer);
  CHECK(opened.error == "cannot write the truth file " + dir.path + "/none/truth.jsonl");
}
