#pragma once
// RAII entities and the domain participant with the project's embedded configuration.
//
// Configuration: the embedded localhost-only XML (DDS_NOTES: lo, no multicast, raised participant
// index, socket buffers, writer cache, a 16 MiB sample bound) is applied first; then the
// deployment XML from the config file (if any); then CYCLONEDDS_URI (if set), each overriding the
// one before, as Cyclone merges a comma-separated configuration list.
#include <dds/dds.h>

#include <cstdint>
#include <string>
#include <utility>
#include <variant>

#include "drivers/dds/NetworkTrace.hpp"
#include "drivers/dds/Status.hpp"

namespace explorb::dds {

// Owns one Cyclone entity handle; deletes it (and its children) on destruction.
class Entity {
 public:
  Entity() = default;
  explicit Entity(dds_entity_t e) noexcept : e_(e) {}
  Entity(Entity&& o) noexcept : e_(std::exchange(o.e_, 0)) {}
  Entity& operator=(Entity&& o) noexcept {
    if (this != &o) {
      reset();
      e_ = std::exchange(o.e_, 0);
    }
    return *this;
  }
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;
  ~Entity() { reset(); }
  void reset() noexcept {
    if (e_ > 0) dds_delete(e_);
    e_ = 0;
  }
  [[nodiscard]] dds_entity_t get() const noexcept { return e_; }
  [[nodiscard]] explicit operator bool() const noexcept { return e_ > 0; }

 private:
  dds_entity_t e_{0};
};

struct DomainConfig {
  std::uint32_t domainId{0};
  std::string deploymentXml;  // extra XML fragment or file URI from the config file; empty = none
};

// The embedded configuration, exactly what the participant starts from.
[[nodiscard]] const char* embeddedConfig() noexcept;
// The configuration list handed to dds_create_domain for `cfg` (embedded, deployment, CYCLONEDDS_URI).
[[nodiscard]] std::string configurationFor(const DomainConfig& cfg);

class Participant {
 public:
  static std::variant<Participant, Status> create(const DomainConfig& cfg);
  [[nodiscard]] dds_entity_t get() const noexcept { return participant_.get(); }
  [[nodiscard]] std::uint32_t domainId() const noexcept { return domainId_; }
  // The interfaces and peers the domain ended up with, from Cyclone's config trace when this
  // process created the domain; not `known` when the configuration sets Tracing itself.
  [[nodiscard]] Network network() const;

 private:
  Participant(Entity participant, std::uint32_t id) : participant_(std::move(participant)), domainId_(id) {}
  // The domain itself is not owned: other participants of this process may share it, and Cyclone
  // releases it at exit.
  Entity participant_;
  std::uint32_t domainId_{0};
};

}  // namespace explorb::dds
