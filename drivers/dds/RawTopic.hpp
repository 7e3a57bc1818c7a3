#pragma once
// Type-agnostic access to a topic of the table as serialized CDR (what the ground station's
// recorder and player need): RawReader takes samples as bytes, RawWriter writes bytes back.
// The bytes are the full CDR representation including the 4-byte encapsulation header, exactly
// what rosbag2 and MCAP's ROS 2 profile store.
#include <dds/dds.h>

#include <cstdint>
#include <functional>
#include <string>
#include <variant>
#include <vector>

#include "drivers/dds/Participant.hpp"
#include "drivers/dds/Qos.hpp"
#include "drivers/dds/Status.hpp"

struct ddsi_sertype;

namespace explorb::dds {

class RawReader {
 public:
  static std::variant<RawReader, Status> create(const Participant& p, std::string_view topic, std::string_view typeName,
                                                QosProfile profile);
  // Takes every available sample; fn(bytes, info) for each with valid data. Returns the count.
  std::variant<std::size_t, Status> take(
      const std::function<void(const std::vector<std::uint8_t>&, const dds_sample_info_t&)>& fn);
  [[nodiscard]] dds_entity_t get() const noexcept { return reader_.get(); }

 private:
  RawReader(Entity topic, Entity reader) : topic_(std::move(topic)), reader_(std::move(reader)) {}
  Entity topic_;
  Entity reader_;
  std::vector<std::uint8_t> buffer_;
};

class RawWriter {
 public:
  static std::variant<RawWriter, Status> create(const Participant& p, std::string_view topic, std::string_view typeName,
                                                QosProfile profile);
  RawWriter(RawWriter&& o) noexcept;
  RawWriter& operator=(RawWriter&&) = delete;
  RawWriter(const RawWriter&) = delete;
  ~RawWriter();
  // Writes one serialized sample (with its encapsulation header). Malformed bytes are refused.
  [[nodiscard]] Status write(const std::uint8_t* data, std::size_t size) const;
  [[nodiscard]] std::uint32_t matchedReaders() const noexcept;

 private:
  RawWriter(Entity topic, Entity writer, const ddsi_sertype* type)
      : topic_(std::move(topic)), writer_(std::move(writer)), type_(type) {}
  Entity topic_;
  Entity writer_;
  const ddsi_sertype* type_{nullptr};  // referenced; released in the destructor
};

}  // namespace explorb::dds
