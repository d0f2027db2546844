#pragma once
/// @file
/// A UDP socket for the frame protocol (POSIX sockets, IPv4), shared by the
/// robot-side binary and the simulator's hardware-in-the-loop source.
/// Opening a socket and resolving a host may allocate; sending and
/// receiving do not.

#include <signal.h>

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace hoptune::robot {

/// An IPv4 address and port, both in host byte order.
struct UdpPeer {
  std::uint32_t address = 0;
  std::uint16_t port = 0;
};

inline bool operator==(const UdpPeer& a, const UdpPeer& b) {
  return a.address == b.address && a.port == b.port;
}
inline bool operator!=(const UdpPeer& a, const UdpPeer& b) { return !(a == b); }

class UdpError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// "HOST:PORT" → peer; HOST is a dotted quad or a name ("localhost").
/// Throws UdpError naming the text.
UdpPeer parseEndpoint(const std::string& text);

/// "udp://HOST:PORT" → peer. Throws UdpError.
UdpPeer parseUdpUrl(const std::string& url);

/// "a.b.c.d:port".
std::string toString(const UdpPeer& peer);

/// An owned, bound UDP socket.
class UdpSocket {
 public:
  /// Binds to `local` (port 0: any free port). Throws UdpError.
  explicit UdpSocket(const UdpPeer& local);
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;
  UdpSocket(UdpSocket&& other) noexcept;
  UdpSocket& operator=(UdpSocket&& other) noexcept;
  ~UdpSocket();

  /// The bound address, with the port the system chose for port 0.
  UdpPeer local() const;

  static constexpr long kTimeout = -1;      ///< receive(): nothing came.
  static constexpr long kInterrupted = -2;  ///< receive(): a signal came.

  /// Waits at most `timeout_s` seconds (< 0: forever) for one datagram and
  /// copies up to `capacity` bytes of it into `buffer`. Returns its full
  /// size (larger than `capacity` when truncated, so an oversized datagram
  /// is recognized), kTimeout or kInterrupted. Throws UdpError on a socket
  /// error.
  ///
  /// `wait_mask`, when given, is the thread's signal mask during the wait
  /// only (ppoll(2)): a signal kept blocked outside the wait and unblocked in
  /// `wait_mask` ends the wait at once (kInterrupted), even when it came
  /// just before it, and never interrupts the work between waits.
  long receive(std::uint8_t* buffer, std::size_t capacity, double timeout_s, UdpPeer& from,
               const sigset_t* wait_mask = nullptr);

  /// Sends one datagram. Returns false when the system refused it.
  bool send(const std::uint8_t* data, std::size_t size, const UdpPeer& to);

 private:
  int fd_ = -1;
};

}  // namespace hoptune::robot
