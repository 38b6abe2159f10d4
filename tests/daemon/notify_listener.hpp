// SPDX-License-Identifier: Apache-2.0
#pragma once
// systemd's end of sd_notify, for tests: a Unix datagram socket to name in NOTIFY_SOCKET, which
// receives each message with the sender's credentials as the kernel attests them (SO_PASSCRED),
// as systemd does to enforce NotifyAccess=main.

#include <sys/types.h>

#include <optional>
#include <string>

namespace sdh::test {

struct NotifyMessage {
  std::string text;  ///< "READY=1\nSTATUS=...", as sent
  pid_t pid = 0;     ///< the sending process
  uid_t uid = 0;

  bool has(const std::string& assignment) const;     ///< one of the message's lines is `assignment`
  std::string value(const std::string& name) const;  ///< the value of NAME=..., or ""
};

class NotifyListener {
 public:
  /// Binds `path`; throws std::runtime_error naming it when it cannot.
  explicit NotifyListener(std::string path);
  NotifyListener(const NotifyListener&) = delete;
  NotifyListener& operator=(const NotifyListener&) = delete;
  ~NotifyListener();

  const std::string& path() const { return path_; }
  /// The next message, waiting at most `timeout_s`; none when the time is up.
  std::optional<NotifyMessage> receive(double timeout_s);

 private:
  std::string path_;
  int fd_ = -1;
};

}  // namespace sdh::test
