// SPDX-License-Identifier: Apache-2.0
#pragma once
// A pseudo-terminal standing in for a USB-serial adapter in the serial channel's tests: the
// channel opens the slave by path, the test plays the hand on the master. Closing the master
// hangs the slave up and removes its node, as unplugging an adapter does.

#include <catch2/catch.hpp>

#include <fcntl.h>
#include <pty.h>
#include <unistd.h>

#include <cstdio>
#include <string>

namespace sdh::test {

class PtyPair {
 public:
  PtyPair() {
    char name[64] = {};
    REQUIRE(::openpty(&master_, &slave_, name, nullptr, nullptr) == 0);
    slave_path_ = name;
    ::fcntl(master_, F_SETFL, ::fcntl(master_, F_GETFL) | O_NONBLOCK);
  }
  PtyPair(const PtyPair&) = delete;
  PtyPair& operator=(const PtyPair&) = delete;
  ~PtyPair() {
    unplug();
    if (slave_ >= 0) ::close(slave_);
  }

  int master() const { return master_; }
  /// The test's own descriptor of the slave, opened before the channel's, so that it reads the
  /// settings the channel makes whatever the channel's exclusive mode.
  int slave() const { return slave_; }
  const std::string& slave_path() const { return slave_path_; }
  void unplug() {
    if (master_ >= 0) ::close(master_);
    master_ = -1;
  }

 private:
  int master_ = -1;
  int slave_ = -1;
  std::string slave_path_;
};

/// Points the symbolic link `link` at `target` in one step, as udev replaces a by-id link.
inline void point_link(const std::string& link, const std::string& target) {
  const std::string fresh = link + ".new";
  ::unlink(fresh.c_str());
  REQUIRE(::symlink(target.c_str(), fresh.c_str()) == 0);
  REQUIRE(std::rename(fresh.c_str(), link.c_str()) == 0);
}

}  // namespace sdh::test
