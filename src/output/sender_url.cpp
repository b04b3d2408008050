#include "output/sender_url.h"

#include <arpa/inet.h>
#include <netdb.h>

#include <cctype>
#include <cstring>

#include "common/error.h"

namespace ft {

namespace {

constexpr size_t kMaxUrlLength = 300;

[[noreturn]] void refuse(const std::string& url, const std::string& why) {
  std::string shown = url.size() > 80 ? url.substr(0, 80) + "..." : url;
  for (char& c : shown)
    if (!std::isprint(static_cast<unsigned char>(c))) c = '?';
  throw Error(Status::kInvalidArgument,
              "sender URL '" + shown + "': " + why +
                  " (expected vmc://HOST[:PORT], opentrack://HOST[:PORT] or osf://HOST[:PORT])");
}

bool valid_hostname(const std::string& h) {
  if (h.empty() || h.size() > 253) return false;
  for (char c : h)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '.' || c == '_')) return false;
  return h.front() != '-' && h.front() != '.';
}

SenderProtocol parse_scheme(const std::string& url, const std::string& scheme) {
  if (scheme == "vmc") return SenderProtocol::kVmc;
  if (scheme == "opentrack") return SenderProtocol::kOpentrack;
  if (scheme == "osf") return SenderProtocol::kOsf;
  refuse(url, "unknown protocol '" + scheme + "'");
}

uint16_t parse_port(const std::string& url, const std::string& digits) {
  if (digits.empty() || digits.size() > 5) refuse(url, "the port must be a number in 1..65535");
  long port = 0;
  for (char c : digits) {
    if (!std::isdigit(static_cast<unsigned char>(c))) refuse(url, "the port must be a number in 1..65535");
    port = port * 10 + (c - '0');
  }
  if (port < 1 || port > 65535) refuse(url, "the port must be a number in 1..65535");
  return static_cast<uint16_t>(port);
}

}  // namespace

const char* protocol_name(SenderProtocol p) {
  switch (p) {
    case SenderProtocol::kVmc: return "vmc";
    case SenderProtocol::kOpentrack: return "opentrack";
    case SenderProtocol::kOsf: return "osf";
  }
  return "?";
}

uint16_t default_port(SenderProtocol p) {
  switch (p) {
    case SenderProtocol::kVmc: return 39539;
    case SenderProtocol::kOpentrack: return 4242;
    case SenderProtocol::kOsf: return 11573;
  }
  return 0;
}

SenderUrl parse_sender_url(const std::string& url) {
  if (url.size() > kMaxUrlLength) refuse(url, "longer than 300 characters");
  size_t sep = url.find("://");
  if (sep == std::string::npos) refuse(url, "no '://' after the protocol");
  SenderUrl out;
  out.protocol = parse_scheme(url, url.substr(0, sep));
  std::string rest = url.substr(sep + 3);
  if (!rest.empty() && rest.back() == '/') rest.pop_back();  // "vmc://host:1/" is common enough
  if (rest.find_first_of("/?#@") != std::string::npos)
    refuse(url, "only HOST[:PORT] may follow '://' (no path, query or user)");
  std::string port_text;
  bool has_port = false;
  if (!rest.empty() && rest.front() == '[') {
    size_t close = rest.find(']');
    if (close == std::string::npos) refuse(url, "an IPv6 address needs its closing ']'");
    out.host = rest.substr(1, close - 1);
    in6_addr v6;
    if (inet_pton(AF_INET6, out.host.c_str(), &v6) != 1) refuse(url, "'" + out.host + "' is not an IPv6 address");
    std::string after = rest.substr(close + 1);
    if (!after.empty()) {
      if (after.front() != ':') refuse(url, "only ':PORT' may follow an IPv6 address");
      port_text = after.substr(1);
      has_port = true;
    }
  } else {
    size_t colon = rest.find(':');
    out.host = rest.substr(0, colon);
    if (colon != std::string::npos) {
      port_text = rest.substr(colon + 1);
      has_port = true;
    }
    if (out.host.empty()) refuse(url, "the host is missing");
    if (!valid_hostname(out.host)) refuse(url, "'" + out.host + "' is not a host name or IPv4 address");
  }
  out.port = has_port ? parse_port(url, port_text) : default_port(out.protocol);
  return out;
}

ResolvedAddress resolve(const SenderUrl& url) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_DGRAM;
  hints.ai_protocol = IPPROTO_UDP;
  addrinfo* found = nullptr;
  std::string port = std::to_string(url.port);
  int rc = getaddrinfo(url.host.c_str(), port.c_str(), &hints, &found);
  if (rc != 0 || found == nullptr)
    throw Error(Status::kNotFound, format("%s sender: cannot resolve host '%s': %s", protocol_name(url.protocol),
                                         url.host.c_str(), gai_strerror(rc)));
  ResolvedAddress out;
  std::memcpy(&out.address, found->ai_addr, found->ai_addrlen);
  out.length = found->ai_addrlen;
  out.family = found->ai_family;
  freeaddrinfo(found);
  char text[INET6_ADDRSTRLEN] = "";
  if (out.family == AF_INET6) {
    inet_ntop(AF_INET6, &reinterpret_cast<sockaddr_in6*>(&out.address)->sin6_addr, text, sizeof(text));
    out.text = std::string("[") + text + "]:" + port;
  } else {
    inet_ntop(AF_INET, &reinterpret_cast<sockaddr_in*>(&out.address)->sin_addr, text, sizeof(text));
    out.text = std::string(text) + ":" + port;
  }
  return out;
}

}  // namespace ft
