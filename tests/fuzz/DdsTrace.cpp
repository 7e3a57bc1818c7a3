// Fuzzes the reading of Cyclone's config trace (drivers/dds/NetworkTrace), which start-up and the
// self-check trust to say whether DDS stayed on loopback. A network reported loopback-only must list
// only loopback addresses and peers; anything else traps. Seeds: traces Cyclone 0.10 wrote.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "drivers/dds/NetworkTrace.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const explorb::dds::Network n =
      explorb::dds::parseNetworkTrace(std::string_view(reinterpret_cast<const char*>(data), size));
  (void)n.describe();
  if (n.loopbackOnly()) {
    if (!n.known) __builtin_trap();
    for (const auto& a : n.addresses) {
      if (!a.starts_with("127.") && a != "::1") __builtin_trap();
    }
    for (const auto& p : n.peers) {
      if (!p.starts_with("127.") && p != "::1") __builtin_trap();
    }
  }
  return 0;
}
