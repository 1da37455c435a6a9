#pragma once
// A UDP socket for the plant link: IPv4, bound or connected to one peer, with receives that
// wait until an absolute CLOCK_MONOTONIC time (ppoll, nanosecond timeouts).
#include <netinet/in.h>

#include <cstdint>
#include <optional>
#include <span>
#include <string>

namespace seatbench::bench::link {

struct Endpoint {
  std::string host = "127.0.0.1";
  int port = 0;
  std::string Text() const { return host + ":" + std::to_string(port); }
};
// "HOST:PORT" or "udp://HOST:PORT" (HOST a dotted IPv4 address or "localhost"); throws
// std::invalid_argument naming `what` and the text
Endpoint ParseEndpoint(const std::string& text, const std::string& what);

// the same IPv4 address and port
bool SameAddress(const sockaddr_in& a, const sockaddr_in& b) noexcept;
// "127.0.0.1:47800"
std::string AddressText(const sockaddr_in& a);

class UdpSocket {
 public:
  UdpSocket();  // throws std::runtime_error when no socket can be made
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;
  ~UdpSocket();

  // listen on the endpoint (port 0: any free one, see LocalPort); throws naming it
  void Bind(const Endpoint& at);
  int LocalPort() const;
  // the peer Send() addresses (a plant's address, or the controller a hello came from)
  void SetPeer(const Endpoint& to);
  void SetPeer(const sockaddr_in& to) noexcept { peer_ = to; }
  // receive from the peer only (connect(2): the kernel drops datagrams from anyone else)
  void ConnectToPeer();
  const sockaddr_in& peer() const noexcept { return peer_; }
  // sends to the peer; false when the kernel refused it (a full buffer, no route)
  bool Send(std::span<const unsigned char> bytes) noexcept;

  struct Received {
    std::size_t bytes = 0;
    std::int64_t at_ns = 0;  // CLOCK_MONOTONIC when it was read
    sockaddr_in from{};
  };
  // the next datagram, waiting until `deadline_ns` (CLOCK_MONOTONIC; in the past: only one
  // already queued); nullopt when none came. A datagram longer than `into` reads as `into`'s
  // size (link::RxBuffer is one byte longer than any datagram: the length check rejects it).
  std::optional<Received> Receive(std::span<unsigned char> into, std::int64_t deadline_ns) noexcept;

 private:
  int fd_ = -1;
  sockaddr_in peer_{};
};

}  // namespace seatbench::bench::link
