// McapReader: plays back MCAP files (https://mcap.dev/spec, format version "0"): those McapWriter
// writes and, generally, any MCAP file whose chunks are uncompressed (compression ""), chunked or
// not, with or without a summary section.
//
// open() reads the whole file once, front to back, and checks it: both magics, every record's
// length against the file size, the Header first and the Footer last, each chunk's
// uncompressed_crc, the DataEnd data_section_crc and the Footer summary_crc (a stored CRC of 0
// means "not computed" and is not checked). It keeps schemas, channels, the summary's Statistics
// and Chunk Index records, and a small index entry per message (no payloads); next() then reads
// each payload from the file in log-time order (ties keep file order).
//
// Errors are returned as strings naming the problem and the byte offset, e.g.
// "bad magic at byte offset 0", "truncated record at byte offset 1234 (Chunk ...)",
// "chunk compression 'zstd' is not supported", "CRC mismatch in Chunk at byte offset 39 ...".
// Nothing throws out of this class.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "sim_bridge/ground/recording/McapTypes.hpp"

namespace explorb::gs {

class McapReader {
 public:
  struct Message {
    uint16_t channelId = 0;
    uint32_t sequence = 0;
    uint64_t logTimeNs = 0;
    uint64_t publishTimeNs = 0;
    std::vector<uint8_t> data;  // ROS 2 "cdr": the CDR sample with its 4-byte encapsulation header
  };

  McapReader() = default;
  ~McapReader() = default;
  McapReader(const McapReader&) = delete;
  McapReader& operator=(const McapReader&) = delete;

  // Returns "" or "<path>: <what is wrong>". On error the reader is left empty.
  std::string open(const std::string& path);
  void close() noexcept;
  bool isOpen() const noexcept { return file_ != nullptr; }

  const std::string& profile() const noexcept { return profile_; }
  const std::string& library() const noexcept { return library_; }
  const std::map<uint16_t, McapSchema>& schemas() const noexcept { return schemas_; }
  const std::map<uint16_t, McapChannel>& channels() const noexcept { return channels_; }
  bool hasStatistics() const noexcept { return hasStatistics_; }
  const McapStatistics& statistics() const noexcept { return statistics_; }
  const std::vector<McapChunkIndex>& chunkIndexes() const noexcept { return chunkIndexes_; }
  size_t messageCount() const noexcept { return entries_.size(); }

  // The next message in log-time order; false at the end or on a read error (then error() says
  // why). Reuses out.data's capacity, so a playback loop does not allocate per message.
  bool next(Message& out);
  void rewind() noexcept { cursor_ = 0; }
  const std::string& error() const noexcept { return error_; }

 private:
  struct FileCloser {
    void operator()(std::FILE* f) const noexcept { std::fclose(f); }
  };
  struct Entry {  // where one message's payload lies in the file
    uint64_t logTimeNs;
    uint64_t publishTimeNs;
    uint64_t dataOffset;
    uint64_t dataSize;
    uint32_t sequence;
    uint16_t channelId;
  };

  std::string scan();
  std::string readAt(uint64_t offset, uint8_t* out, size_t size);
  std::string handleRecord(uint8_t opcode, uint64_t recordOffset, const uint8_t* content, uint64_t length,
                           bool inChunk);
  std::string handleChunk(uint64_t recordOffset, const uint8_t* content, uint64_t length);
  std::string handleFooter(uint64_t recordOffset, const uint8_t* content, uint64_t length);

  std::unique_ptr<std::FILE, FileCloser> file_;
  uint64_t fileSize_ = 0;
  std::string profile_;
  std::string library_;
  std::map<uint16_t, McapSchema> schemas_;
  std::map<uint16_t, McapChannel> channels_;
  bool hasStatistics_ = false;
  McapStatistics statistics_;
  std::vector<McapChunkIndex> chunkIndexes_;
  std::vector<Entry> entries_;
  size_t cursor_ = 0;
  std::string error_;

  // Scan state.
  bool sawHeader_ = false;
  bool sawDataEnd_ = false;
  uint64_t dataEndEnd_ = 0;  // offset just past the DataEnd record
};

}  // namespace explorb::gs
