// Fuzzes the DDS sample validators (drivers/dds/Validation) the way a sample reaches them: the
// bytes are a serialized sample as it arrives off the wire (4-byte encapsulation header, then CDR),
// checked and byte-swapped by Cyclone's own normaliser (what serdata_default_from_ser does to every
// received sample), deserialised by Cyclone's dds_stream_read with the generated type's ops, and
// then validated. The first input byte picks the type. Bytes Cyclone refuses never reach the
// validator, as on a reader. Seeds: tests/fuzz/SeedWriter.cpp (the samples of the DDS tests).
#include <dds/ddsi/ddsi_cdrstream.h>

#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "drivers/dds/Types.hpp"
#include "drivers/dds/Validation.hpp"

namespace {

using namespace explorb::dds;

template <typename T>
void deserialiseAndValidate(const std::uint8_t* data, std::size_t size) {
  if (size < 4 || size > UINT32_MAX) return;
  // Encapsulation identifier (big-endian on the wire): CDR_BE 0, CDR_LE 1, CDR2_BE 6, CDR2_LE 7.
  const unsigned identifier = static_cast<unsigned>(data[0]) << 8 | data[1];
  const unsigned options = static_cast<unsigned>(data[2]) << 8 | data[3];
  if (identifier != 0 && identifier != 1 && identifier != 6 && identifier != 7) return;
  const std::uint32_t xcdr = identifier >= 6 ? 2 : 1;
  const bool swap = ((identifier & 1) == 0) != (std::endian::native == std::endian::big);
  const std::uint32_t padding = options & 3;
  const std::uint32_t payload = static_cast<std::uint32_t>(size - 4);
  if (payload < padding) return;
  const std::uint32_t length = payload - padding;
  // Cyclone keeps the payload 8-byte aligned; normalisation swaps in place.
  std::vector<std::uint64_t> buffer((length + 7) / 8 + 1);
  std::memcpy(buffer.data(), data + 4, length);
  char* cdr = reinterpret_cast<char*>(buffer.data());
  const dds_topic_descriptor_t* desc = TypeTraits<T>::descriptor();
  std::uint32_t offset = 0;
  if (dds_stream_normalize_data(cdr, &offset, length, swap, xcdr, desc->m_ops) == nullptr) return;

  dds_istream_t is;
  dds_istream_init(&is, length, cdr, xcdr);
  T sample;
  std::memset(&sample, 0, sizeof sample);
  dds_stream_read(&is, reinterpret_cast<char*>(&sample), desc->m_ops);
  const Verdict v = validate(sample);
  if (!v.ok && v.reason[0] == '\0') __builtin_trap();  // a rejection must say why
  dds_stream_free_sample(&sample, desc->m_ops);
  dds_istream_fini(&is);
}

using Fn = void (*)(const std::uint8_t*, std::size_t);
constexpr Fn kTypes[] = {
    deserialiseAndValidate<Image>,         deserialiseAndValidate<CameraInfo>,  deserialiseAndValidate<LaserScan>,
    deserialiseAndValidate<OccupancyGrid>, deserialiseAndValidate<PoseStamped>, deserialiseAndValidate<Twist>,
    deserialiseAndValidate<Clock>,         deserialiseAndValidate<State>,       deserialiseAndValidate<PoseGraph>,
    deserialiseAndValidate<Frontiers>,     deserialiseAndValidate<Timing>,      deserialiseAndValidate<Health>,
    deserialiseAndValidate<Command>,
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  kTypes[data[0] % (sizeof kTypes / sizeof kTypes[0])](data + 1, size - 1);
  return 0;
}
