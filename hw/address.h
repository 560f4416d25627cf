#pragma once
// The address grammar every hw/ socket shares (the UDP link, the relay): an IPv4 dotted quad or
// "localhost", a colon, a port 0..65535, so one address string works for all of them.

#include <netinet/in.h>

#include <string>

namespace s4c::hw {

/// Parses "host:port". Throws ConfigError starting with `what` and naming the part that is
/// wrong (no colon, the port, the host). Not real-time.
sockaddr_in ParseIpv4Address(const std::string& text, const char* what);

}  // namespace s4c::hw
