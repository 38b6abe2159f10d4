// SPDX-License-Identifier: Apache-2.0
// sdh-candump's decoding, over a log written from the references: the SDH2 reference's worked
// example, its ASCII replies and errors, the DSACON32m stop-push packet and a one-texel frame.
#include "bus_decoder.hpp"
#include "candump_log.hpp"

#include <catch2/catch.hpp>

#include <fstream>
#include <string>
#include <vector>

using namespace sdh;
using namespace sdh::tools;
using Catch::Detail::Approx;

TEST_CASE("a recorded session decodes into the messages it carries", "[bus_decoder]") {
  std::ifstream log(SDH_TEST_DATA_DIR "/session.log");
  REQUIRE(log);
  BusDecoder decoder(link::kSdh2CanIds, link::kTactileCanIds);
  std::vector<DecodedMessage> messages;
  int bad_lines = 0;
  for (std::string line; std::getline(log, line);) {
    const LogLine parsed = parse_candump_line(line);
    if (!parsed.ok) {
      ++bad_lines;
      continue;
    }
    decoder.add(parsed.logged, messages);
  }
  std::vector<std::string> texts;
  for (const DecodedMessage& m : messages) texts.push_back(std::string(m.stream) + " " + m.text);
  const std::vector<std::string> expected = {
      "host>hand ascii ver",
      "hand>host VER=0.0.3.1",
      "host>hand binary p [0, -10, 10, -10, 10, -10, 10]",
      "hand>host binary p ok [0, -10, 10, -10, 10, -10, 10]",
      "host>hand ascii (not a command) -> the hand answers E13 cmd_unknown",
      "hand>host E13 cmd_unknown",
      "host>tactile configure_acquisition off rle rate 0",
      "tactile>host frame t=1000 ms rle: matrix 1 (finger 0 distal) 1 texels, peak 500",
  };
  CHECK(texts == expected);
  CHECK(bad_lines == 1);
  // The p write crossed four frames; the message carries the time of the last one.
  CHECK(messages[2].time_s == Approx(12.0007).margin(1e-9));
  const std::vector<std::string> summary = decoder.summary();
  CHECK(summary[1].find("1 debug lines") != std::string::npos);
  CHECK(summary[4] == "other frames: 1");
}
