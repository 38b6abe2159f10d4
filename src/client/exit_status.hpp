// SPDX-License-Identifier: Apache-2.0
#pragma once
// sdh-teleop's exit statuses, for scripts. Stable: documented in --help and in the README
// ("The operator's client").

namespace sdh::client {

enum ExitStatus : int {
  kExitOk = 0,
  kExitDaemonError = 1,     ///< the daemon answered `err`; its message went to stderr
  kExitUsage = 2,           ///< a bad command line
  kExitCannotConnect = 3,   ///< the socket is missing, refused the connection or is not ours to use
  kExitConnectionLost = 4,  ///< the daemon went away before replying, or during watch/record
  kExitBadReply = 5,        ///< no reply within --timeout, or a reply that does not fit the protocol
  kExitCannotWrite = 6,     ///< record: the CSV file cannot be created or written
  kExitNoCalibration = 7,   ///< calibrate: the readings give no scale; why is on stderr
};

}  // namespace sdh::client
