#include "host/link/transport.h"

#include <errno.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <string.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

#include <chrono>
#include <cmath>

#include "common/error.h"

namespace apprentice::link {
namespace {

int toMs(double timeout_s) {
  if (!(timeout_s > 0)) return 0;
  return static_cast<int>(std::ceil(std::min(timeout_s, 3.6e6) * 1000.0));
}

speed_t speedOf(uint32_t baud) {
  switch (baud) {
    case 1200: return B1200;
    case 2400: return B2400;
    case 4800: return B4800;
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    case 460800: return B460800;
    case 500000: return B500000;
    case 576000: return B576000;
    case 921600: return B921600;
    case 1000000: return B1000000;
    case 1152000: return B1152000;
    case 1500000: return B1500000;
    case 2000000: return B2000000;
    case 2500000: return B2500000;
    case 3000000: return B3000000;
    case 3500000: return B3500000;
    case 4000000: return B4000000;
    default: return B0;
  }
}

class FdTransport final : public Transport {
 public:
  FdTransport(int fd, std::string url) : Transport(fd, std::move(url)) {}
};

}  // namespace

Transport::Transport(int fd, std::string url) : fd_(fd), url_(std::move(url)) {
  if (::pipe2(wake_, O_NONBLOCK | O_CLOEXEC) != 0) {
    ::close(fd_);
    throw Error(url_ + ": pipe: " + strerror(errno));
  }
}

Transport::~Transport() {
  if (fd_ >= 0) ::close(fd_);
  if (wake_[0] >= 0) ::close(wake_[0]);
  if (wake_[1] >= 0) ::close(wake_[1]);
}

void Transport::interrupt() {
  const uint8_t b = 1;
  ssize_t r = ::write(wake_[1], &b, 1);
  (void)r;
}

size_t Transport::read(uint8_t* buf, size_t max, double timeout_s) {
  pollfd p[2] = {{fd_, POLLIN, 0}, {wake_[0], POLLIN, 0}};
  int r = ::poll(p, 2, toMs(timeout_s));
  if (r < 0) {
    if (errno == EINTR) return 0;
    throw Error(url_ + ": poll: " + strerror(errno));
  }
  if (p[1].revents & POLLIN) {
    uint8_t drain[64];
    while (::read(wake_[0], drain, sizeof(drain)) > 0) {
    }
    return 0;
  }
  if (r == 0) return 0;
  for (;;) {
    ssize_t n = ::read(fd_, buf, max);
    if (n > 0) return size_t(n);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return 0;
    if (n == 0 || errno == EIO || (p[0].revents & POLLHUP))
      throw Error(url_ + ": the link was closed by the other side");
    throw Error(url_ + ": read: " + strerror(errno));
  }
}

void Transport::writeAll(const uint8_t* buf, size_t n, double timeout_s) {
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  size_t done = 0;
  while (done < n) {
    ssize_t w = ::send(fd_, buf + done, n - done, MSG_DONTWAIT | MSG_NOSIGNAL);
    if (w < 0 && errno == ENOTSOCK) w = ::write(fd_, buf + done, n - done);
    if (w > 0) {
      done += size_t(w);
      continue;
    }
    if (w < 0 && errno == EINTR) continue;
    if (w < 0 && errno != EAGAIN && errno != EWOULDBLOCK)
      throw Error(url_ + ": write: " + strerror(errno));
    const double left_s =
        std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
    if (left_s <= 0) throw Error(url_ + ": write timed out (the link does not take data)");
    pollfd p{fd_, POLLOUT, 0};
    ::poll(&p, 1, toMs(left_s));
    if (p.revents & (POLLERR | POLLHUP))
      throw Error(url_ + ": the link was closed by the other side");
  }
}

std::unique_ptr<Transport> openTcp(const LinkUrl& url, double timeout_s) {
  const std::string where = url.str();
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* res = nullptr;
  const std::string port = std::to_string(url.port);
  if (int e = ::getaddrinfo(url.host.c_str(), port.c_str(), &hints, &res); e != 0)
    throw Error(where + ": cannot resolve host '" + url.host + "': " + gai_strerror(e));
  std::string last_error = "no address";
  for (addrinfo* a = res; a; a = a->ai_next) {
    int fd = ::socket(a->ai_family, a->ai_socktype | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    if (fd < 0) continue;
    int r = ::connect(fd, a->ai_addr, a->ai_addrlen);
    if (r != 0 && errno == EINPROGRESS) {
      pollfd p{fd, POLLOUT, 0};
      r = ::poll(&p, 1, toMs(timeout_s));
      if (r == 0) {
        ::close(fd);
        last_error = "timed out";
        continue;
      }
      int err = 0;
      socklen_t len = sizeof(err);
      ::getsockopt(fd, SOL_SOCKET, SO_ERROR, &err, &len);
      errno = err;
      r = err == 0 ? 0 : -1;
    }
    if (r != 0) {
      last_error = strerror(errno);
      ::close(fd);
      continue;
    }
    int one = 1;
    ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof(one));
    ::freeaddrinfo(res);
    return std::make_unique<FdTransport>(fd, where);
  }
  ::freeaddrinfo(res);
  throw Error(where + ": cannot connect: " + last_error +
              " (is apprentice-firmware or the simulator serving this URL?)");
}

std::unique_ptr<Transport> openSerial(const LinkUrl& url) {
  const std::string where = url.str();
  const speed_t speed = speedOf(url.baud);
  if (speed == B0) throw Error(where + ": unsupported baud rate " + std::to_string(url.baud));
  int fd = ::open(url.device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) throw Error(where + ": cannot open " + url.device + ": " + strerror(errno));
  termios t{};
  if (!::isatty(fd) || ::tcgetattr(fd, &t) != 0) {
    ::close(fd);
    throw Error(where + ": " + url.device + " is not a serial line (tty)");
  }
  ::cfmakeraw(&t);
  t.c_cflag |= CLOCAL | CREAD;
  t.c_cflag &= ~(CSTOPB | CRTSCTS | PARENB);
  t.c_iflag &= ~(IXON | IXOFF | IXANY);
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  ::cfsetispeed(&t, speed);
  ::cfsetospeed(&t, speed);
  if (::tcsetattr(fd, TCSANOW, &t) != 0) {
    const std::string why = strerror(errno);
    ::close(fd);
    throw Error(where + ": cannot set raw mode at " + std::to_string(url.baud) + " baud: " + why);
  }
  ::tcflush(fd, TCIOFLUSH);  // what a previous session left behind is not ours
  return std::make_unique<FdTransport>(fd, where);
}

std::unique_ptr<Transport> openTransport(const LinkUrl& url, double timeout_s) {
  return url.kind == LinkUrl::Kind::kTcp ? openTcp(url, timeout_s) : openSerial(url);
}

}  // namespace apprentice::link
