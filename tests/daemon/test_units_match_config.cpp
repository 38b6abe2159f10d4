// SPDX-License-Identifier: Apache-2.0
// The units, the sysusers and tmpfiles snippets and the default configuration name the same
// socket, group, user and directory, and the unit's limits allow what the configuration asks:
// a change to one that the others do not follow fails here rather than on the hand's PC.
#include "config.hpp"
#include "listen_socket.hpp"
#include "scoped_env.hpp"
#include "temp_dir.hpp"

#include <catch2/catch.hpp>

#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

using namespace sdh::daemon;
using namespace sdh::test;

namespace {

/// A unit file's settings as "Section.Key" → value (the last one, as systemd reads most keys).
std::map<std::string, std::string> read_unit(const std::string& name) {
  std::ifstream in(std::string(SDH_SYSTEMD_UNIT_DIR) + "/" + name);
  REQUIRE(in);
  std::map<std::string, std::string> settings;
  std::string section;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#' || line[0] == ';') continue;
    if (line[0] == '[') {
      section = line.substr(1, line.find(']') - 1);
    } else if (const std::size_t equals = line.find('='); equals != std::string::npos) {
      settings[section + "." + line.substr(0, equals)] = line.substr(equals + 1);
    }
  }
  return settings;
}

/// The words of a snippet's first line that is not a comment (sysusers.d, tmpfiles.d).
std::vector<std::string> first_entry(const std::string& name) {
  std::ifstream in(std::string(SDH_SYSTEMD_UNIT_DIR) + "/" + name);
  REQUIRE(in);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream words(line);
    std::vector<std::string> entry;
    for (std::string word; words >> word;) entry.push_back(word);
    return entry;
  }
  return {};
}

}  // namespace

TEST_CASE("the units, snippets and default configuration agree", "[units]") {
  const ConfigResult loaded = load_config(SDH_CONFIG_DIR "/sdh-teleopd.toml");
  INFO(loaded.error);
  REQUIRE(loaded.config);
  const DaemonConfig& config = *loaded.config;
  const auto service = read_unit("sdh-teleopd.service");
  const auto socket = read_unit("sdh-teleopd.socket");
  const std::vector<std::string> user = first_entry("sdh-teleop.sysusers.conf");
  const std::vector<std::string> directory = first_entry("sdh-teleop.tmpfiles.conf");
  REQUIRE(user.size() >= 2);
  REQUIRE(directory.size() >= 5);
  const std::filesystem::path socket_dir = std::filesystem::path(config.socket_path).parent_path();

  // One socket, one group.
  CHECK(socket.at("Socket.ListenStream") == config.socket_path);
  CHECK(socket.at("Socket.SocketGroup") == config.socket_group);
  CHECK(socket.at("Socket.Service") == "sdh-teleopd.service");
  CHECK(service.at("Unit.Requires") == "sdh-teleopd.socket");
  // The daemon runs as the user sysusers makes, in the socket's group.
  CHECK(user[0] == "u");
  CHECK(service.at("Service.User") == user[1]);
  CHECK(service.at("Service.Group") == config.socket_group);
  // The socket's directory: made at boot by tmpfiles, kept by the service as its RuntimeDirectory.
  CHECK(directory[0] == "d");
  CHECK(directory[1] == socket_dir.string());
  CHECK(directory[3] == user[1]);
  CHECK(directory[4] == config.socket_group);
  CHECK(socket_dir.parent_path() == "/run");
  CHECK(service.at("Service.RuntimeDirectory") == socket_dir.filename().string());
  CHECK(service.at("Service.RuntimeDirectoryMode") == directory[2]);
  CHECK(service.at("Service.RuntimeDirectoryPreserve") == "yes");  // the socket unit's socket lives there
  // The flight recorder's dumps go where the unit lets it write: within its StateDirectory.
  const std::filesystem::path dumps(config.recorder_directory);
  CHECK(dumps.parent_path() == std::filesystem::path("/var/lib") / service.at("Service.StateDirectory"));
  // Real time within the unit's limits.
  CHECK(std::stoi(service.at("Service.LimitRTPRIO")) >= config.realtime.priority);
  CHECK(service.at("Service.RestrictRealtime") == "no");
}

TEST_CASE("the socket unit's mode is the mode the daemon gives a socket it makes itself", "[units]") {
  TempDir dir;
  ScopedEnv env;
  env.unset("LISTEN_FDS").unset("LISTEN_PID");
  const ListenSocket::Opened made = ListenSocket::open(dir / "command.sock", "");
  REQUIRE(made.socket);
  struct stat st {};
  REQUIRE(::stat((dir / "command.sock").c_str(), &st) == 0);
  const std::string mode = read_unit("sdh-teleopd.socket").at("Socket.SocketMode");
  CHECK(static_cast<mode_t>(std::stoul(mode, nullptr, 8)) == (st.st_mode & 07777));
}
