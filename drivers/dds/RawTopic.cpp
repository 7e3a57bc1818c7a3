#include "drivers/dds/RawTopic.hpp"

#include <dds/ddsi/ddsi_serdata.h>
#include <dds/ddsi/ddsi_sertype.h>
#include <unistd.h>

#include <cstdlib>

#include "drivers/dds/Endpoint.hpp"
#include "drivers/dds/Types.hpp"

namespace explorb::dds {
namespace {

std::variant<Entity, Status> topicFor(const Participant& p, std::string_view topic, std::string_view typeName) {
  const dds_topic_descriptor_t* desc = descriptorForType(typeName);
  if (desc == nullptr)
    return Status{DDS_RETCODE_BAD_PARAMETER, "type " + std::string(typeName) + " is not one of ours"};
  return detail::createTopic(p, desc, topic);
}

// The C API gives no getter for a topic's serializer type, which ddsi_serdata_from_ser needs. It
// is found by writing one zeroed sample through a private partition to a local reader and
// taking it as serialized data: the sample carries the topic's type. No remote reader sees it.
const ddsi_sertype* sertypeOf(const Participant& p, dds_entity_t topic, const dds_topic_descriptor_t* desc) {
  const std::string partition = "__explorb_sertype_probe_" + std::to_string(getpid());
  const char* parts[] = {partition.c_str()};
  dds_qos_t* qos = dds_create_qos();
  dds_qset_partition(qos, 1, parts);
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  Entity pub(dds_create_publisher(p.get(), qos, nullptr));
  Entity sub(dds_create_subscriber(p.get(), qos, nullptr));
  Entity w(dds_create_writer(pub.get(), topic, qos, nullptr));
  Entity r(dds_create_reader(sub.get(), topic, qos, nullptr));
  dds_delete_qos(qos);
  if (!w || !r) return nullptr;
  void* sample = std::calloc(1, desc->m_size);
  const dds_return_t rc = dds_write(w.get(), sample);
  std::free(sample);
  if (rc < 0) return nullptr;
  ddsi_serdata* sd = nullptr;
  dds_sample_info_t info{};
  for (int attempt = 0; attempt < 100; ++attempt) {
    if (dds_takecdr(r.get(), &sd, 1, &info, DDS_ANY_STATE) == 1) break;
    sd = nullptr;
    usleep(1000);
  }
  if (sd == nullptr) return nullptr;
  const ddsi_sertype* type = ddsi_sertype_ref(sd->type);
  ddsi_serdata_unref(sd);
  return type;
}

}  // namespace

std::variant<RawReader, Status> RawReader::create(const Participant& p, std::string_view topic,
                                                  std::string_view typeName, QosProfile profile) {
  auto t = topicFor(p, topic, typeName);
  if (auto* s = std::get_if<Status>(&t)) return *s;
  const Qos qos(profile);
  const dds_entity_t r = dds_create_reader(p.get(), std::get<Entity>(t).get(), qos.get(), nullptr);
  if (r < 0) return Status{r, "create reader on " + std::string(topic)};
  return RawReader(std::move(std::get<Entity>(t)), Entity(r));
}

std::variant<std::size_t, Status> RawReader::take(
    const std::function<void(const std::vector<std::uint8_t>&, const dds_sample_info_t&)>& fn) {
  std::size_t n = 0;
  for (;;) {
    ddsi_serdata* sd = nullptr;
    dds_sample_info_t info{};
    const dds_return_t rc = dds_takecdr(reader_.get(), &sd, 1, &info, DDS_ANY_STATE);
    if (rc < 0) return Status{rc, "take serialized"};
    if (rc == 0) return n;
    if (info.valid_data) {
      buffer_.resize(ddsi_serdata_size(sd));
      ddsi_serdata_to_ser(sd, 0, buffer_.size(), buffer_.data());
      fn(buffer_, info);
      ++n;
    }
    ddsi_serdata_unref(sd);
  }
}

std::variant<RawWriter, Status> RawWriter::create(const Participant& p, std::string_view topic,
                                                  std::string_view typeName, QosProfile profile) {
  auto t = topicFor(p, topic, typeName);
  if (auto* s = std::get_if<Status>(&t)) return *s;
  const Qos qos(profile);
  const dds_entity_t topicHandle = std::get<Entity>(t).get();
  const dds_entity_t w = dds_create_writer(p.get(), topicHandle, qos.get(), nullptr);
  if (w < 0) return Status{w, "create writer on " + std::string(topic)};
  const ddsi_sertype* type = sertypeOf(p, topicHandle, descriptorForType(typeName));
  if (type == nullptr) {
    dds_delete(w);
    return Status{DDS_RETCODE_ERROR, "find the serializer of " + std::string(topic)};
  }
  return RawWriter(std::move(std::get<Entity>(t)), Entity(w), type);
}

RawWriter::RawWriter(RawWriter&& o) noexcept
    : topic_(std::move(o.topic_)), writer_(std::move(o.writer_)), type_(std::exchange(o.type_, nullptr)) {}

RawWriter::~RawWriter() {
  writer_.reset();
  if (type_ != nullptr) ddsi_sertype_unref(const_cast<ddsi_sertype*>(type_));
}

Status RawWriter::write(const std::uint8_t* data, std::size_t size) const {
  ddsrt_iovec_t iov{};
  iov.iov_base = const_cast<std::uint8_t*>(data);
  iov.iov_len = static_cast<ddsrt_iov_len_t>(size);
  ddsi_serdata* sd = ddsi_serdata_from_ser_iov(type_, SDK_DATA, 1, &iov, size);
  if (sd == nullptr)
    return Status{DDS_RETCODE_BAD_PARAMETER, "serialized sample of " + std::to_string(size) + " bytes does not decode"};
  return Status::check(dds_writecdr(writer_.get(), sd), "write serialized");  // takes the reference
}

std::uint32_t RawWriter::matchedReaders() const noexcept { return detail::matchedReaders(writer_.get()); }

}  // namespace explorb::dds
