#include "bench/realtime/udp.hpp"

#include <arpa/inet.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "bench/realtime/rt_thread.hpp"

namespace seatbench::bench::link {

namespace {

sockaddr_in Address(const Endpoint& e) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(e.port));
  const std::string host = e.host == "localhost" ? "127.0.0.1" : e.host;
  if (inet_pton(AF_INET, host.c_str(), &a.sin_addr) != 1) {
    throw std::invalid_argument("'" + e.host + "' is not an IPv4 address (e.g. 127.0.0.1)");
  }
  return a;
}

}  // namespace

Endpoint ParseEndpoint(const std::string& text, const std::string& what) {
  std::string t = text;
  if (t.rfind("udp://", 0) == 0) t = t.substr(6);
  const auto colon = t.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == t.size()) {
    throw std::invalid_argument(what + " '" + text + "': expected HOST:PORT, e.g. 127.0.0.1:47800");
  }
  Endpoint e;
  e.host = t.substr(0, colon);
  const std::string port = t.substr(colon + 1);
  std::size_t used = 0;
  int p = -1;
  try {
    p = std::stoi(port, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != port.size() || p < 0 || p > 65535) {
    throw std::invalid_argument(what + " '" + text + "': the port '" + port + "' is not 0 ... 65535");
  }
  e.port = p;
  try {
    Address(e);
  } catch (const std::invalid_argument& err) {
    throw std::invalid_argument(what + " '" + text + "': " + err.what());
  }
  return e;
}

UdpSocket::UdpSocket() : fd_(socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0)) {
  if (fd_ < 0) throw std::runtime_error(std::string("cannot open a UDP socket: ") + std::strerror(errno));
}

UdpSocket::~UdpSocket() {
  if (fd_ >= 0) close(fd_);
}

void UdpSocket::Bind(const Endpoint& at) {
  const sockaddr_in a = Address(at);
  if (bind(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
    throw std::invalid_argument("cannot listen on udp://" + at.Text() + ": " + std::strerror(errno));
  }
}

int UdpSocket::LocalPort() const {
  sockaddr_in a{};
  socklen_t len = sizeof a;
  getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len);
  return ntohs(a.sin_port);
}

void UdpSocket::SetPeer(const Endpoint& to) { peer_ = Address(to); }

void UdpSocket::ConnectToPeer() {
  if (connect(fd_, reinterpret_cast<const sockaddr*>(&peer_), sizeof peer_) != 0) {
    throw std::invalid_argument("cannot address udp://" + AddressText(peer_) + ": " + std::strerror(errno));
  }
}

bool SameAddress(const sockaddr_in& a, const sockaddr_in& b) noexcept {
  return a.sin_addr.s_addr == b.sin_addr.s_addr && a.sin_port == b.sin_port;
}

std::string AddressText(const sockaddr_in& a) {
  char host[INET_ADDRSTRLEN] = "?";
  inet_ntop(AF_INET, &a.sin_addr, host, sizeof host);
  return std::string(host) + ":" + std::to_string(ntohs(a.sin_port));
}

bool UdpSocket::Send(std::span<const unsigned char> bytes) noexcept {
  return sendto(fd_, bytes.data(), bytes.size(), 0, reinterpret_cast<const sockaddr*>(&peer_), sizeof peer_) ==
         static_cast<ssize_t>(bytes.size());
}

std::optional<UdpSocket::Received> UdpSocket::Receive(std::span<unsigned char> into, std::int64_t deadline_ns) noexcept {
  for (;;) {
    const std::int64_t left = std::max<std::int64_t>(deadline_ns - MonotonicNs(), 0);
    timespec ts{static_cast<time_t>(left / 1'000'000'000), static_cast<long>(left % 1'000'000'000)};
    pollfd p{fd_, POLLIN, 0};
    const int ready = ppoll(&p, 1, &ts, nullptr);
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) return std::nullopt;
    Received r;
    socklen_t len = sizeof r.from;
    // without blocking: poll's readiness may be spurious (a datagram dropped on a bad checksum)
    const ssize_t n =
        recvfrom(fd_, into.data(), into.size(), MSG_TRUNC | MSG_DONTWAIT, reinterpret_cast<sockaddr*>(&r.from), &len);
    r.at_ns = MonotonicNs();
    if (n < 0) {
      if (errno == EINTR || errno == EAGAIN || errno == EWOULDBLOCK) continue;
      // a refused earlier send (ICMP port unreachable) reads as an error once: wait on
      if (errno == ECONNREFUSED) continue;
      return std::nullopt;
    }
    // MSG_TRUNC returns the real length; a longer datagram reads as `into`'s size
    r.bytes = std::min(static_cast<std::size_t>(n), into.size());
    return r;
  }
}

}  // namespace seatbench::bench::link
