// McapWriter: records timestamped messages into an MCAP file (https://mcap.dev/spec, format
// version "0") that Foxglove Studio and `ros2 bag` (rosbag2_storage_mcap) open directly.
//
// ROS 2 profile (https://mcap.dev/spec/registry, profile "ros2"): schemas have encoding "ros2msg"
// and hold the concatenated .msg text; channels have message encoding "cdr"; each message's data is
// the serialized CDR sample INCLUDING its 4-byte encapsulation header (e.g. 00 01 00 00 for CDR
// little-endian), exactly as rosbag2 stores it. The writer itself does not interpret payloads.
//
// Layout written (no DDS dependency, no compression):
//   magic, Header, { Chunk (compression "", ~1 MiB of Schema/Channel/Message records, CRC-32 of the
//   records), one MessageIndex per channel present in it }*, Schema/Channel records of unused ones,
//   DataEnd (CRC-32 of every byte before it, leading magic included), summary: Schema*, Channel*,
//   Statistics, ChunkIndex*, then one SummaryOffset per group, Footer (summary CRC-32), magic.
//
// Crash safety: everything goes to `path + ".part"`; close() renames it to `path` only once the
// file is complete and flushed (fsync), so the final name never holds a half-written file.
// Not thread-safe: one thread records (the ground station's recorder thread).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "sim_bridge/ground/recording/McapFormat.hpp"
#include "sim_bridge/ground/recording/McapTypes.hpp"

namespace explorb::gs {

class McapWriter {
 public:
  // A chunk is closed before the message that would take it past this size (a bigger message
  // gets a chunk of its own).
  static constexpr uint64_t kChunkSize = 1024 * 1024;

  McapWriter() = default;
  ~McapWriter();  // an open file is finished as by close() (errors are lost: call close())
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  // Creates `path + ".part"` and writes the magic and Header. Returns "" or the error.
  std::string open(const std::string& path, const std::string& profile = "ros2",
                   const std::string& library = "explorb-gs");

  // Returns the new schema id (1, 2, ...), or 0 when not open or out of ids.
  uint16_t addSchema(std::string_view name, std::string_view encoding, std::string_view data);

  // Returns the new channel id (1, 2, ...), or 0 when not open, out of ids, or schemaId is
  // neither 0 (no schema) nor an id from addSchema().
  uint16_t addChannel(uint16_t schemaId, std::string_view topic, std::string_view messageEncoding,
                      const std::map<std::string, std::string>& metadata = {});

  // Appends one message (log times need not be ordered). Returns "" or the error; after an I/O
  // error every call returns it and the file stays a ".part".
  std::string write(uint16_t channelId, uint32_t sequence, uint64_t logTimeNs, uint64_t publishTimeNs,
                    const uint8_t* data, size_t size);

  // Writes the last chunk, the summary and the footer, flushes, renames ".part" to the final name.
  // Returns "" or the error (then the ".part" file is left for inspection).
  std::string close();

  bool isOpen() const noexcept { return file_ != nullptr; }
  const std::string& path() const noexcept { return path_; }

 private:
  struct FileCloser {
    void operator()(std::FILE* f) const noexcept { std::fclose(f); }
  };
  struct SchemaEntry {
    McapSchema schema;
    bool written = false;  // already in the data section
  };
  struct ChannelEntry {
    McapChannel channel;
    bool written = false;
    uint64_t messageCount = 0;
  };

  std::string emit(const uint8_t* data, size_t size);
  std::string emit(const std::vector<uint8_t>& bytes) { return emit(bytes.data(), bytes.size()); }
  std::string fail(std::string message);
  std::string flushChunk();
  std::string finish();
  static void appendSchema(std::vector<uint8_t>& out, const McapSchema& schema);
  static void appendChannel(std::vector<uint8_t>& out, const McapChannel& channel);
  void reset();

  std::unique_ptr<std::FILE, FileCloser> file_;
  std::string path_;
  std::string partPath_;
  std::string error_;    // sticky I/O error
  uint64_t offset_ = 0;  // bytes written so far
  mcap::Crc32 crc_;      // data section CRC, then (after DataEnd) the summary CRC

  std::vector<SchemaEntry> schemas_;    // id = index + 1
  std::vector<ChannelEntry> channels_;  // id = index + 1

  std::vector<uint8_t> chunk_;  // records of the open chunk
  uint64_t chunkStartNs_ = 0;
  uint64_t chunkEndNs_ = 0;
  std::map<uint16_t, std::vector<std::pair<uint64_t, uint64_t>>> chunkMessageIndex_;
  std::vector<McapChunkIndex> chunkIndexes_;

  uint64_t messageCount_ = 0;
  uint64_t messageStartNs_ = 0;
  uint64_t messageEndNs_ = 0;
  std::vector<uint8_t> scratch_;
};

}  // namespace explorb::gs
