// Plain records of an MCAP file (https://mcap.dev/spec, format version "0"), as McapReader returns
// them and McapWriter keeps them. Field names follow the spec's record tables.
#pragma once

#include <cstdint>
#include <map>
#include <string>

namespace explorb::gs {

// Schema record (op 0x03). ROS 2 profile: name "pkg/msg/Type", encoding "ros2msg", data the
// concatenated .msg text (the type's definition, then each dependency after a "====" line).
struct McapSchema {
  uint16_t id = 0;  // never 0: 0 means "no schema" in a Channel
  std::string name;
  std::string encoding;
  std::string data;  // bytes, conforming to `encoding`
};

// Channel record (op 0x04). ROS 2 profile: message encoding "cdr"; metadata usually holds
// "offered_qos_profiles" (the YAML rosbag2 writes).
struct McapChannel {
  uint16_t id = 0;
  uint16_t schemaId = 0;  // 0: no schema
  std::string topic;
  std::string messageEncoding;
  std::map<std::string, std::string> metadata;
};

// Statistics record (op 0x0B), from the summary section.
struct McapStatistics {
  uint64_t messageCount = 0;
  uint16_t schemaCount = 0;
  uint32_t channelCount = 0;
  uint32_t attachmentCount = 0;
  uint32_t metadataCount = 0;
  uint32_t chunkCount = 0;
  uint64_t messageStartTimeNs = 0;
  uint64_t messageEndTimeNs = 0;
  std::map<uint16_t, uint64_t> channelMessageCounts;
};

// Chunk Index record (op 0x08), from the summary section. Offsets are from the start of the file.
struct McapChunkIndex {
  uint64_t messageStartTimeNs = 0;
  uint64_t messageEndTimeNs = 0;
  uint64_t chunkStartOffset = 0;
  uint64_t chunkLength = 0;  // whole Chunk record, opcode and length prefix included
  std::map<uint16_t, uint64_t> messageIndexOffsets;
  uint64_t messageIndexLength = 0;
  std::string compression;
  uint64_t compressedSize = 0;
  uint64_t uncompressedSize = 0;
};

}  // namespace explorb::gs
