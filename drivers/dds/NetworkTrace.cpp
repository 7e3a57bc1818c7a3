#include "drivers/dds/NetworkTrace.hpp"

#include <algorithm>

namespace explorb::dds {
namespace {

// The text after "KEY: " on a trace line, or empty when the line has no such part.
std::string_view after(std::string_view line, std::string_view key) {
  const std::size_t at = line.find(key);
  return at == std::string_view::npos ? std::string_view{} : line.substr(at + key.size());
}

// The comma-separated items of a trace value, trimmed.
std::vector<std::string_view> items(std::string_view s) {
  std::vector<std::string_view> out;
  while (!s.empty()) {
    const std::size_t comma = s.find(',');
    std::string_view item = s.substr(0, comma);
    while (!item.empty() && item.front() == ' ') item.remove_prefix(1);
    while (!item.empty() && (item.back() == ' ' || item.back() == '\r')) item.remove_suffix(1);
    if (!item.empty()) out.push_back(item);
    if (comma == std::string_view::npos) break;
    s.remove_prefix(comma + 1);
  }
  return out;
}

// "udp/127.0.0.1:7410" or "udp6/[::1]:7410" (or without the port) -> "127.0.0.1", "::1".
std::string hostOf(std::string_view locator) {
  if (const std::size_t slash = locator.find('/'); slash != std::string_view::npos) locator.remove_prefix(slash + 1);
  if (!locator.empty() && locator.front() == '[') {
    const std::size_t close = locator.find(']');
    return std::string(locator.substr(1, close == std::string_view::npos ? std::string_view::npos : close - 1));
  }
  if (std::count(locator.begin(), locator.end(), ':') == 1) locator = locator.substr(0, locator.find(':'));
  return std::string(locator);
}

void addOnce(std::vector<std::string>& v, std::string s) {
  if (!s.empty() && std::find(v.begin(), v.end(), s) == v.end()) v.push_back(std::move(s));
}

bool isLoopback(std::string_view address) { return address.starts_with("127.") || address == "::1"; }

}  // namespace

Network parseNetworkTrace(std::string_view trace) {
  Network n;
  while (!trace.empty()) {
    const std::size_t eol = trace.find('\n');
    const std::string_view line = trace.substr(0, eol);
    trace.remove_prefix(eol == std::string_view::npos ? trace.size() : eol + 1);
    if (const std::string_view v = after(line, "selected interfaces: "); !v.empty()) {
      n.known = true;
      for (std::string_view item : items(v)) addOnce(n.interfaces, std::string(item.substr(0, item.find(' '))));
    } else if (const std::string_view ip = after(line, "ownip: "); !ip.empty()) {
      for (std::string_view item : items(ip)) addOnce(n.addresses, hostOf(item));
    } else if (const std::string_view peer = after(line, "add_peer_addresses: add "); !peer.empty()) {
      const std::vector<std::string_view> locators = items(peer);  // the first names the host, then ":port"s
      if (!locators.empty()) addOnce(n.peers, hostOf(locators.front()));
    } else if (line.find("Multicast Ports: ") != std::string_view::npos) {
      n.multicast = true;
    }
  }
  return n;
}

bool Network::loopbackOnly() const {
  return known && std::all_of(addresses.begin(), addresses.end(), isLoopback) &&
         std::all_of(peers.begin(), peers.end(), isLoopback);
}

std::string Network::describe() const {
  if (!known) return "interfaces and peers not known";
  std::string s = "interfaces";
  for (std::size_t i = 0; i < interfaces.size(); ++i) s += (i == 0 ? " " : ", ") + interfaces[i];
  s += " (";
  for (std::size_t i = 0; i < addresses.size(); ++i) s += (i == 0 ? "" : ", ") + addresses[i];
  s += "); peers";
  if (peers.empty()) s += " none";
  for (std::size_t i = 0; i < peers.size(); ++i) s += (i == 0 ? " " : ", ") + peers[i];
  s += multicast ? "; multicast" : "; no multicast";
  return s;
}

}  // namespace explorb::dds
