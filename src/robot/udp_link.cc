#include "robot/udp_link.h"

#include <arpa/inet.h>
#include <netdb.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <ctime>

namespace hoptune::robot {
namespace {

sockaddr_in toSockaddr(const UdpPeer& peer) {
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(peer.address);
  addr.sin_port = htons(peer.port);
  return addr;
}

UdpPeer fromSockaddr(const sockaddr_in& addr) {
  return UdpPeer{ntohl(addr.sin_addr.s_addr), ntohs(addr.sin_port)};
}

std::string systemError(const std::string& what) { return what + ": " + std::strerror(errno); }

}  // namespace

UdpPeer parseEndpoint(const std::string& text) {
  const std::size_t colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size()) {
    throw UdpError("'" + text + "': expected HOST:PORT, e.g. 127.0.0.1:9870");
  }
  const std::string host = text.substr(0, colon);
  const std::string port_text = text.substr(colon + 1);
  unsigned long port = 0;
  for (const char c : port_text) {
    if (c < '0' || c > '9' || port > 65535) {
      throw UdpError("'" + text + "': port '" + port_text + "' is not a number in [0, 65535]");
    }
    port = port * 10 + static_cast<unsigned long>(c - '0');
  }
  if (port > 65535) {
    throw UdpError("'" + text + "': port '" + port_text + "' is not a number in [0, 65535]");
  }
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_DGRAM;
  addrinfo* result = nullptr;
  const int rc = ::getaddrinfo(host.c_str(), nullptr, &hints, &result);
  if (rc != 0 || result == nullptr) {
    throw UdpError("'" + text + "': cannot resolve host '" + host + "': " + ::gai_strerror(rc));
  }
  sockaddr_in addr{};
  std::memcpy(&addr, result->ai_addr, sizeof addr);
  ::freeaddrinfo(result);
  UdpPeer peer = fromSockaddr(addr);
  peer.port = static_cast<std::uint16_t>(port);
  return peer;
}

UdpPeer parseUdpUrl(const std::string& url) {
  const std::string scheme = "udp://";
  if (url.compare(0, scheme.size(), scheme) != 0) {
    throw UdpError("'" + url + "': expected udp://HOST:PORT");
  }
  return parseEndpoint(url.substr(scheme.size()));
}

std::string toString(const UdpPeer& peer) {
  char text[INET_ADDRSTRLEN] = {};
  const in_addr addr{htonl(peer.address)};
  ::inet_ntop(AF_INET, &addr, text, sizeof text);
  return std::string(text) + ":" + std::to_string(peer.port);
}

UdpSocket::UdpSocket(const UdpPeer& local) {
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw UdpError(systemError("cannot create a UDP socket"));
  const sockaddr_in addr = toSockaddr(local);
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    const std::string message = systemError("cannot bind UDP socket to " + toString(local));
    ::close(fd_);
    fd_ = -1;
    throw UdpError(message);
  }
}

UdpSocket::UdpSocket(UdpSocket&& other) noexcept : fd_(other.fd_) { other.fd_ = -1; }

UdpSocket& UdpSocket::operator=(UdpSocket&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = other.fd_;
    other.fd_ = -1;
  }
  return *this;
}

UdpSocket::~UdpSocket() {
  if (fd_ >= 0) ::close(fd_);
}

UdpPeer UdpSocket::local() const {
  sockaddr_in addr{};
  socklen_t length = sizeof addr;
  if (::getsockname(fd_, reinterpret_cast<sockaddr*>(&addr), &length) != 0) {
    throw UdpError(systemError("getsockname"));
  }
  return fromSockaddr(addr);
}

long UdpSocket::receive(std::uint8_t* buffer, std::size_t capacity, double timeout_s,
                        UdpPeer& from, const sigset_t* wait_mask) {
  pollfd pfd{fd_, POLLIN, 0};
  timespec timeout{};
  timespec* timeout_ptr = nullptr;
  if (timeout_s >= 0.0) {
    const double whole = std::floor(timeout_s);
    timeout.tv_sec = static_cast<time_t>(whole);
    timeout.tv_nsec = static_cast<long>((timeout_s - whole) * 1e9);
    if (timeout.tv_nsec > 999999999L) timeout.tv_nsec = 999999999L;
    timeout_ptr = &timeout;
  }
  const int ready = ::ppoll(&pfd, 1, timeout_ptr, wait_mask);
  if (ready < 0) {
    if (errno == EINTR) return kInterrupted;
    throw UdpError(systemError("poll on UDP socket"));
  }
  if (ready == 0) return kTimeout;
  sockaddr_in addr{};
  socklen_t length = sizeof addr;
  // MSG_TRUNC: the datagram's real size, so an oversized one is refused.
  const ssize_t n =
      ::recvfrom(fd_, buffer, capacity, MSG_TRUNC, reinterpret_cast<sockaddr*>(&addr), &length);
  if (n < 0) {
    if (errno == EINTR) return kInterrupted;
    // ECONNREFUSED: an ICMP error from an earlier send; nothing to read.
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == ECONNREFUSED) return kTimeout;
    throw UdpError(systemError("recvfrom"));
  }
  from = fromSockaddr(addr);
  return static_cast<long>(n);
}

bool UdpSocket::send(const std::uint8_t* data, std::size_t size, const UdpPeer& to) {
  const sockaddr_in addr = toSockaddr(to);
  const ssize_t n =
      ::sendto(fd_, data, size, 0, reinterpret_cast<const sockaddr*>(&addr), sizeof addr);
  return n == static_cast<ssize_t>(size);
}

}  // namespace hoptune::robot
