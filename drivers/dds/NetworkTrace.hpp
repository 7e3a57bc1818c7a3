#pragma once
// What network a DDS domain ended up on: the addresses of the interfaces Cyclone selected and the
// unicast peers it added, read from its own configuration trace (the `config` tracing category).
// Cyclone DDS 0.10 has no API that says so, and CYCLONEDDS_URI can override the embedded
// localhost-only configuration (SPEC section 8: start-up says what DDS ended up with, and the
// self-check warns when it is not loopback).
#include <string>
#include <string_view>
#include <vector>

namespace explorb::dds {

struct Network {
  bool known{false};                    // false: the trace said nothing (see Participant::network)
  std::vector<std::string> interfaces;  // selected interfaces, by name
  std::vector<std::string> addresses;   // their own addresses ("ownip"), without the "udp/" kind
  std::vector<std::string> peers;       // unicast discovery peers, without kind and port
  bool multicast{false};                // multicast used on the selected interfaces
  // Every address and peer is on the loopback network (127.0.0.0/8, ::1): nothing leaves the host.
  [[nodiscard]] bool loopbackOnly() const;
  // One line: "interfaces lo (127.0.0.1); peers 127.0.0.1; no multicast".
  [[nodiscard]] std::string describe() const;
};

// Parses the lines of a Cyclone trace ("...: selected interfaces: lo (index 1 priority 2)",
// "...: ownip: udp/127.0.0.1", "...: add_peer_addresses: add udp/127.0.0.1:7410, :7412",
// "...: presumed robust multicast support, ..."). Anything else is ignored; `known` is set once the
// selected interfaces were read.
[[nodiscard]] Network parseNetworkTrace(std::string_view trace);

}  // namespace explorb::dds
