#include "drivers/dds/Participant.hpp"

#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>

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

namespace {

// Cyclone's config trace for one domain creation, in a temporary file read and removed right after
// (see NetworkTrace.hpp). It is left out when the deployment XML or CYCLONEDDS_URI names Tracing:
// their trace goes where they said, and the network is not known.
class ConfigTrace {
 public:
  explicit ConfigTrace(const std::string& config) {
    if (config.find("Tracing") != std::string::npos) return;
    const char* dir = std::getenv("TMPDIR");
    std::string path = std::string(dir != nullptr && *dir != '\0' ? dir : "/tmp") + "/explorb-dds-XXXXXX";
    const int fd = mkstemp(path.data());
    if (fd < 0) return;
    ::close(fd);
    path_ = std::move(path);
  }
  ConfigTrace(const ConfigTrace&) = delete;
  ConfigTrace& operator=(const ConfigTrace&) = delete;
  ~ConfigTrace() {
    if (!path_.empty()) ::unlink(path_.c_str());
  }
  [[nodiscard]] std::string fragment() const {
    return path_.empty() ? std::string()
                         : "<Tracing><Category>config</Category><OutputFile>" + path_ + "</OutputFile></Tracing>,";
  }
  [[nodiscard]] Network read() const {
    if (path_.empty()) return {};
    std::ifstream in(path_);
    std::ostringstream text;
    text << in.rdbuf();
    return parseNetworkTrace(text.str());
  }

 private:
  std::string path_;
};

// What each domain of this process ended up with: a second participant on a domain finds it
// created already, with no trace of its own.
Network networkOf(std::uint32_t domain, const Network* created) {
  static std::mutex mutex;
  static std::map<std::uint32_t, Network> networks;
  const std::lock_guard lock(mutex);
  if (created != nullptr) networks[domain] = *created;
  const auto it = networks.find(domain);
  return it == networks.end() ? Network{} : it->second;
}

}  // namespace

std::variant<Participant, Status> Participant::create(const DomainConfig& cfg) {
  if (cfg.domainId > 232) {
    return Status{DDS_RETCODE_BAD_PARAMETER, "domain id " + std::to_string(cfg.domainId) + " (expected 0..232)"};
  }
  const auto id = static_cast<dds_domainid_t>(cfg.domainId);
  const std::string config = configurationFor(cfg);
  const ConfigTrace trace(config);
  const dds_entity_t d = dds_create_domain(id, (trace.fragment() + config).c_str());
  if (d < 0 && d != DDS_RETCODE_PRECONDITION_NOT_MET) {  // NOT_MET: this process created it already
    return Status{d, "create DDS domain " + std::to_string(id) + " (check the deployment XML and CYCLONEDDS_URI)"};
  }
  if (d >= 0) {
    const Network created = trace.read();
    (void)networkOf(cfg.domainId, &created);
  }
  const dds_entity_t p = dds_create_participant(id, nullptr, nullptr);
  if (p < 0) return Status{p, "create DDS participant on domain " + std::to_string(id)};
  return Participant(Entity(p), cfg.domainId);
}

Network Participant::network() const { return networkOf(domainId_, nullptr); }

}  // namespace explorb::dds
