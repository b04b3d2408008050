// ft::SenderUrl - a sender's destination, parsed from "SCHEME://HOST[:PORT]".
//
// Represents: protocol (vmc, opentrack, osf), host (a name, a dotted IPv4
// address or a bracketed IPv6 address) and UDP port (the protocol's default
// when absent: vmc 39539, opentrack 4242, osf 11573).
// Promises: parse_sender_url() accepts only that form and throws
// ft::Error(Status::kInvalidArgument) with a message naming what is wrong; it
// never touches the network. resolve() looks the host up (getaddrinfo) and
// throws Status::kNotFound when it cannot be resolved.
// Thread safety: pure functions.
#pragma once

#include <cstdint>
#include <string>

#include <sys/socket.h>

namespace ft {

enum class SenderProtocol : int { kVmc = 1, kOpentrack = 2, kOsf = 3 };

struct SenderUrl {
  SenderProtocol protocol = SenderProtocol::kVmc;
  std::string host;  // without brackets for IPv6
  uint16_t port = 0;
};

SenderUrl parse_sender_url(const std::string& url);
const char* protocol_name(SenderProtocol p);
uint16_t default_port(SenderProtocol p);

struct ResolvedAddress {
  sockaddr_storage address{};
  socklen_t length = 0;
  int family = 0;
  std::string text;  // "127.0.0.1:39539" or "[::1]:39539"
};
ResolvedAddress resolve(const SenderUrl& url);

}  // namespace ft
