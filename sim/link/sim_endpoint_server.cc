#include "sim/link/sim_endpoint_server.h"

#include <arpa/inet.h>
#include <errno.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <string.h>
#include <sys/socket.h>
#include <unistd.h>

#include <exception>

#include "wire/frame.h"
#include "common/error.h"

namespace apprentice::sim {

namespace {
/// A client with more than this many unsent response bytes is not reading: drop it.
constexpr size_t kMaxClientBacklog = 16 * 1024 * 1024;
}  // namespace

struct SimEndpointServer::Client {
  int fd = -1;
  wire::FrameDecoderN<wire::kMaxSimMessageSize> decoder;
  std::string tx;  // framed answers not yet taken by the socket
  bool dead = false;
  ~Client() {
    if (fd >= 0) ::close(fd);
  }
  void flush() {
    while (!tx.empty()) {
      ssize_t r = ::send(fd, tx.data(), tx.size(), MSG_DONTWAIT | MSG_NOSIGNAL);
      if (r > 0) {
        tx.erase(0, size_t(r));
        continue;
      }
      if (r < 0 && errno == EINTR) continue;
      if (r < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return;
      dead = true;
      return;
    }
  }
};

SimEndpointServer::SimEndpointServer(const std::string& host, uint16_t port) : host_(host) {
  const std::string where = "sim endpoint tcp://" + host + ":" + std::to_string(port);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(port);
  if (inet_pton(AF_INET, host.c_str(), &addr.sin_addr) != 1)
    throw Error(where + ": host '" + host + "' is not an IPv4 address such as 127.0.0.1");
  listen_fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (listen_fd_ < 0) throw Error(where + ": socket: " + strerror(errno));
  int one = 1;
  ::setsockopt(listen_fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof(one));
  if (::bind(listen_fd_, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0 ||
      ::listen(listen_fd_, 8) != 0) {
    const std::string why = strerror(errno);
    ::close(listen_fd_);
    listen_fd_ = -1;
    throw Error(where + ": cannot listen: " + why);
  }
  socklen_t len = sizeof(addr);
  ::getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&addr), &len);
  port_ = ntohs(addr.sin_port);
}

SimEndpointServer::~SimEndpointServer() {
  clients_.clear();
  if (listen_fd_ >= 0) ::close(listen_fd_);
}

std::string SimEndpointServer::url() const {
  return "tcp://" + host_ + ":" + std::to_string(port_);
}

void SimEndpointServer::answer(Client& c, const SimResponse& resp) {
  std::string payload;
  resp.SerializeToString(&payload);
  std::string frame(wire::maxFrameSizeFor(payload.size()), '\0');
  const size_t n = wire::encodeFrame(reinterpret_cast<const uint8_t*>(payload.data()),
                                   payload.size(), reinterpret_cast<uint8_t*>(frame.data()),
                                   frame.size());
  frame.resize(n);
  c.tx += frame;
  if (c.tx.size() > kMaxClientBacklog) c.dead = true;
}

int SimEndpointServer::poll(const SimRequestHandler& handler) {
  for (;;) {
    int fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd < 0) break;
    int one = 1;
    ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof(one));
    auto c = std::make_unique<Client>();
    c->fd = fd;
    clients_.push_back(std::move(c));
    ++counters_.clients;
  }
  int handled = 0;
  uint8_t buf[4096];
  for (auto& cp : clients_) {
    Client& c = *cp;
    // Bounded per poll: at most 64 KiB read from each client.
    for (int reads = 0; reads < 16 && !c.dead; ++reads) {
      ssize_t r = ::recv(c.fd, buf, sizeof(buf), MSG_DONTWAIT);
      if (r < 0 && errno == EINTR) continue;
      if (r < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) break;
      if (r <= 0) {
        c.dead = true;
        break;
      }
      for (ssize_t i = 0; i < r; ++i) {
        const wire::FrameEvent ev = c.decoder.push(buf[i]);
        if (ev == wire::FrameEvent::kNone) continue;
        if (ev != wire::FrameEvent::kFrame) {
          ++counters_.bad_frames;
          continue;
        }
        SimRequest req;
        SimResponse resp;
        if (!req.ParseFromArray(c.decoder.payload(), int(c.decoder.size()))) {
          ++counters_.bad_requests;
          resp.set_ok(false);
          resp.set_error("sim endpoint: frame is not a valid SimRequest");
        } else if (req.body_case() == SimRequest::BODY_NOT_SET) {
          ++counters_.bad_requests;
          resp.set_id(req.id());
          resp.set_ok(false);
          resp.set_error("sim endpoint: SimRequest " + std::to_string(req.id()) +
                         " has no body this simulator knows");
        } else {
          ++counters_.requests;
          ++handled;
          try {
            resp = handler(req);
          } catch (const std::exception& e) {
            resp.Clear();
            resp.set_ok(false);
            resp.set_error(e.what());
          }
          resp.set_id(req.id());
        }
        answer(c, resp);
      }
    }
    if (!c.dead) c.flush();
  }
  for (size_t i = 0; i < clients_.size();) {
    if (clients_[i]->dead) {
      clients_.erase(clients_.begin() + long(i));
    } else {
      ++i;
    }
  }
  return handled;
}

}  // namespace apprentice::sim
