// SPDX-License-Identifier: Apache-2.0
#include "sdh/link/serial_channel.hpp"

#include "monotonic_clock.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <utility>

namespace sdh::link {

namespace {

/// The termios speed constant of a rate in kSupportedBauds.
speed_t speed_constant(std::uint32_t baud) {
  switch (baud) {
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    case 460800: return B460800;
    case 921600: return B921600;
    default: return B0;
  }
}

/// What an error from the first attempt at start-up says about the configuration, or empty
/// when it is a state of the device that may pass (missing, busy, hung up), to be retried.
std::string startup_refusal(const std::string& device, std::uint32_t baud, int error) {
  const std::string where = "serial " + device + ": ";
  switch (error) {
    case ENOTTY:
    case EISDIR: return where + "not a serial port (" + std::strerror(error) + ")";
    case EACCES:
    case EPERM:
      return where + std::strerror(error) +
             " (the daemon's user needs read and write access to it: the dialout group on Debian)";
    case EINVAL: return where + "the port does not take " + std::to_string(baud) + " baud";
    default: return {};
  }
}

}  // namespace

std::string SerialByteChannel::supported_bauds() {
  std::string list;
  for (const std::uint32_t baud : kSupportedBauds) list += (list.empty() ? "" : ", ") + std::to_string(baud);
  return list;
}

SerialByteChannel::Opened SerialByteChannel::open(const std::string& device, std::uint32_t baud, Timing timing) {
  if (!supports_baud(baud)) {
    return {std::nullopt,
            "serial " + device + ": " + std::to_string(baud) + " baud is not supported (" + supported_bauds() + ")"};
  }
  SerialByteChannel channel(device, baud, timing);
  const double now_s = monotonic_s();
  const int error = channel.open_device(now_s);
  if (error != 0) {
    if (std::string refusal = startup_refusal(device, baud, error); !refusal.empty()) return {std::nullopt, refusal};
    channel.fail(now_s, error);
  }
  return {std::move(channel), {}};
}

SerialByteChannel::SerialByteChannel(std::string device, std::uint32_t baud, Timing timing)
    : device_(std::move(device)), baud_(baud), timing_(timing), retry_s_(timing.first_retry_s) {}

SerialByteChannel::SerialByteChannel(SerialByteChannel&& other) noexcept
    : device_(std::move(other.device_)),
      baud_(other.baud_),
      timing_(other.timing_),
      fd_(std::exchange(other.fd_, -1)),
      open_rdev_(other.open_rdev_),
      next_attempt_s_(other.next_attempt_s_),
      next_node_check_s_(other.next_node_check_s_),
      retry_s_(other.retry_s_),
      rx_(other.rx_),
      tx_(other.tx_),
      counters_(other.counters_) {}

SerialByteChannel::~SerialByteChannel() {
  if (fd_ >= 0) ::close(fd_);
}

std::size_t SerialByteChannel::send(std::span<const std::uint8_t> bytes) { return connected() ? tx_.push(bytes) : 0; }

void SerialByteChannel::service() {
  const double now_s = monotonic_s();
  if (fd_ < 0 && now_s >= next_attempt_s_) {
    if (const int error = open_device(now_s); error != 0) fail(now_s, error);
  }
  if (fd_ >= 0) transfer(now_s);
}

int SerialByteChannel::open_device(double now_s) {
  // Non-blocking: an open of a port whose modem lines are down would otherwise wait for carrier.
  const int fd = ::open(device_.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return errno;
  const auto give_up = [fd](int error) {
    ::close(fd);
    return error;
  };
  termios t{};
  if (::tcgetattr(fd, &t) != 0) return give_up(errno);  // ENOTTY: a file, /dev/null, ...
  // A second program on the port would take bytes meant for this one.
  if (::ioctl(fd, TIOCEXCL) != 0) return give_up(errno);
  // Binary protocols: no line editing, no echo, no CR/LF translation, no XON/XOFF bytes eaten
  // (both protocols carry 0x11 and 0x13 as data), no hardware handshake (the hands do not
  // wire RTS/CTS), and modem lines ignored (CLOCAL), since a three-wire cable has none.
  ::cfmakeraw(&t);
  t.c_cflag &= ~static_cast<tcflag_t>(CSIZE | PARENB | CSTOPB | CRTSCTS);
  t.c_cflag |= CS8 | CLOCAL | CREAD;
  t.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
  // With O_NONBLOCK, read() returns at once with whatever has arrived.
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  const speed_t speed = speed_constant(baud_);
  ::cfsetispeed(&t, speed);
  ::cfsetospeed(&t, speed);
  if (::tcsetattr(fd, TCSANOW, &t) != 0) return give_up(errno);
  // tcsetattr succeeds when any of the settings took; a driver that ignores the speed is caught here.
  termios set{};
  if (::tcgetattr(fd, &set) != 0) return give_up(errno);
  if (::cfgetospeed(&set) != speed || ::cfgetispeed(&set) != speed) return give_up(EINVAL);
  // What the port held from before this open belongs to no request of ours.
  ::tcflush(fd, TCIOFLUSH);
  struct stat st {};
  if (::fstat(fd, &st) != 0) return give_up(errno);
  fd_ = fd;
  open_rdev_ = st.st_rdev;
  next_node_check_s_ = now_s + timing_.node_check_s;
  retry_s_ = timing_.first_retry_s;
  ++counters_.opens;
  return 0;
}

void SerialByteChannel::fail(double now_s, int error) {
  if (fd_ >= 0) {
    ++counters_.disconnects;
    ::close(fd_);
    fd_ = -1;
  } else {
    ++counters_.open_failures;
  }
  counters_.last_errno = error;
  next_attempt_s_ = now_s + retry_s_;
  retry_s_ = std::min(2 * retry_s_, timing_.max_retry_s);
  // What was queued belonged to the device that went away; the protocol layers resynchronise.
  rx_.clear();
  tx_.clear();
}

bool SerialByteChannel::node_unchanged(int& error) const {
  struct stat st {};
  if (::stat(device_.c_str(), &st) != 0) {
    error = errno;
    return false;
  }
  if (st.st_rdev != open_rdev_) {
    error = ENODEV;
    return false;
  }
  return true;
}

void SerialByteChannel::transfer(double now_s) {
  if (now_s >= next_node_check_s_) {
    next_node_check_s_ = now_s + timing_.node_check_s;
    if (int error = 0; !node_unchanged(error)) return fail(now_s, error);
  }
  // A device that goes away hangs its terminal up. Reads then return 0, which with VMIN = 0 is
  // also "nothing waiting", so the hang-up is read from poll; writes would give EIO.
  pollfd p{fd_, POLLIN, 0};
  if (::poll(&p, 1, 0) < 0 && errno != EINTR) return fail(now_s, errno);
  if ((p.revents & (POLLHUP | POLLERR | POLLNVAL)) != 0) return fail(now_s, EIO);

  std::array<std::uint8_t, 1024> chunk;
  while (rx_.free_space() > 0) {
    const ssize_t n = ::read(fd_, chunk.data(), std::min(chunk.size(), rx_.free_space()));
    if (n > 0) {
      rx_.push(std::span(chunk).first(static_cast<std::size_t>(n)));
      counters_.bytes_received += static_cast<std::uint64_t>(n);
      continue;
    }
    if (n == 0 || errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) break;
    return fail(now_s, errno);  // EIO, ENXIO, ENODEV: the device is gone
  }
  if (rx_.free_space() == 0) ++counters_.receive_overflow_stalls;

  while (!tx_.empty()) {
    const std::size_t n = tx_.peek(chunk);
    const ssize_t written = ::write(fd_, chunk.data(), n);
    if (written > 0) {
      tx_.drop(static_cast<std::size_t>(written));
      counters_.bytes_sent += static_cast<std::uint64_t>(written);
      continue;
    }
    if (written == 0 || errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) break;
    return fail(now_s, errno);
  }
}

}  // namespace sdh::link
