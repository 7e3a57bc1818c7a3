#include "drivers/dds/Participant.hpp"

#include <cstdlib>

namespace explorb::dds {

const char* embeddedConfig() noexcept {
  return R"(<CycloneDDS xmlns="https://cdds.io/config"><Domain id="any">
  <General>
    <Interfaces><NetworkInterface name="lo"/></Interfaces>
    <AllowMulticast>false</AllowMulticast>
    <MaxMessageSize>65500B</MaxMessageSize>
    <FragmentSize>62000B</FragmentSize>
  </General>
  <Discovery>
    <ParticipantIndex>auto</ParticipantIndex>
    <MaxAutoParticipantIndex>30</MaxAutoParticipantIndex>
    <Peers><Peer address="127.0.0.1"/></Peers>
  </Discovery>
  <Internal>
    <SocketReceiveBufferSize max="4MB"/>
    <Watermarks><WhcHigh>8MB</WhcHigh></Watermarks>
    <MaxSampleSize>16MB</MaxSampleSize>
  </Internal>
</Domain></CycloneDDS>)";
}

std::string configurationFor(const DomainConfig& cfg) {
  std::string config = embeddedConfig();
  if (!cfg.deploymentXml.empty()) config += "," + cfg.deploymentXml;
  if (const char* uri = std::getenv("CYCLONEDDS_URI"); uri != nullptr && *uri != '\0') config += "," + std::string(uri);
  return config;
}

std::variant<Participant, Status> Participant::create(const DomainConfig& cfg) {
  if (cfg.domainId > 232) {
    return Status{DDS_RETCODE_BAD_PARAMETER, "domain id " + std::to_string(cfg.domainId) + " (expected 0..232)"};
  }
  const auto id = static_cast<dds_domainid_t>(cfg.domainId);
  const std::string config = configurationFor(cfg);
  const dds_entity_t d = dds_create_domain(id, config.c_str());
  if (d < 0 && d != DDS_RETCODE_PRECONDITION_NOT_MET) {  // NOT_MET: this process created it already
    return Status{d, "create DDS domain " + std::to_string(id) + " (check the deployment XML and CYCLONEDDS_URI)"};
  }
  const dds_entity_t p = dds_create_participant(id, nullptr, nullptr);
  if (p < 0) return Status{p, "create DDS participant on domain " + std::to_string(id)};
  return Participant(Entity(p), cfg.domainId);
}

}  // namespace explorb::dds
