// McapWriter: see McapWriter.hpp. Record layouts follow https://mcap.dev/spec ("Records").
#include "sim_bridge/ground/recording/McapWriter.hpp"

#include <unistd.h>  // fsync

#include "drivers/formats/AtomicFile.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <exception>
#include <limits>

namespace explorb::gs {
namespace {

constexpr uint64_t kMaxString = std::numeric_limits<uint32_t>::max();

std::string errnoText() { return std::strerror(errno); }

}  // namespace

McapWriter::~McapWriter() {
  if (file_) (void)close();
}

void McapWriter::reset() {
  file_.reset();
  error_.clear();
  offset_ = 0;
  crc_.reset();
  schemas_.clear();
  channels_.clear();
  chunk_.clear();
  chunkMessageIndex_.clear();
  chunkIndexes_.clear();
  chunkStartNs_ = chunkEndNs_ = 0;
  messageCount_ = messageStartNs_ = messageEndNs_ = 0;
}

std::string McapWriter::fail(std::string message) {
  if (error_.empty()) error_ = "McapWriter: " + partPath_ + ": " + message;
  return error_;
}

std::string McapWriter::emit(const uint8_t* data, size_t size) {
  if (size == 0) return {};
  if (std::fwrite(data, 1, size, file_.get()) != size) return fail("write failed: " + errnoText());
  crc_.update(data, size);
  offset_ += size;
  return {};
}

std::string McapWriter::open(const std::string& path, const std::string& profile, const std::string& library) {
  if (file_) return "McapWriter: already open (" + partPath_ + ")";
  if (path.empty()) return "McapWriter: empty path";
  try {
    reset();
    path_ = path;
    partPath_ = formats::partPathOf(path).string();
    file_.reset(std::fopen(partPath_.c_str(), "wb"));
    if (!file_) return "McapWriter: cannot create " + partPath_ + ": " + errnoText();
    std::vector<uint8_t> bytes(mcap::kMagic.begin(), mcap::kMagic.end());
    const size_t content = mcap::beginRecord(bytes, mcap::op::kHeader);  // spec: Header (op=0x01)
    mcap::putStr(bytes, profile);
    mcap::putStr(bytes, library);
    mcap::endRecord(bytes, content);
    std::string err = emit(bytes);
    if (!err.empty()) {
      file_.reset();
      std::remove(partPath_.c_str());
    }
    return err;
  } catch (const std::exception& e) {
    file_.reset();
    return std::string("McapWriter: open failed: ") + e.what();
  }
}

uint16_t McapWriter::addSchema(std::string_view name, std::string_view encoding, std::string_view data) {
  if (!file_ || schemas_.size() >= std::numeric_limits<uint16_t>::max()) return 0;
  if (std::max({name.size(), encoding.size(), data.size()}) > kMaxString) return 0;
  try {
    SchemaEntry entry;
    entry.schema.id = static_cast<uint16_t>(schemas_.size() + 1);
    entry.schema.name = name;
    entry.schema.encoding = encoding;
    entry.schema.data = data;
    schemas_.push_back(std::move(entry));
    return schemas_.back().schema.id;
  } catch (const std::exception&) {
    return 0;
  }
}

uint16_t McapWriter::addChannel(uint16_t schemaId, std::string_view topic, std::string_view messageEncoding,
                                const std::map<std::string, std::string>& metadata) {
  if (!file_ || channels_.size() >= std::numeric_limits<uint16_t>::max()) return 0;
  if (schemaId > schemas_.size()) return 0;
  if (topic.size() > kMaxString || messageEncoding.size() > kMaxString) return 0;
  try {
    ChannelEntry entry;
    entry.channel.id = static_cast<uint16_t>(channels_.size() + 1);
    entry.channel.schemaId = schemaId;
    entry.channel.topic = topic;
    entry.channel.messageEncoding = messageEncoding;
    entry.channel.metadata = metadata;
    uint64_t mapBytes = 0;
    for (const auto& [key, value] : metadata) mapBytes += 8 + key.size() + value.size();
    if (mapBytes > kMaxString) return 0;
    channels_.push_back(std::move(entry));
    return channels_.back().channel.id;
  } catch (const std::exception&) {
    return 0;
  }
}

// Schema (op=0x03): id u16, name String, encoding String, data uint32-length-prefixed bytes.
void McapWriter::appendSchema(std::vector<uint8_t>& out, const McapSchema& schema) {
  const size_t content = mcap::beginRecord(out, mcap::op::kSchema);
  mcap::putU16(out, schema.id);
  mcap::putStr(out, schema.name);
  mcap::putStr(out, schema.encoding);
  mcap::putStr(out, schema.data);
  mcap::endRecord(out, content);
}

// Channel (op=0x04): id u16, schema_id u16, topic String, message_encoding String,
// metadata Map<String, String> (uint32 byte length, then key/value Strings, keys sorted).
void McapWriter::appendChannel(std::vector<uint8_t>& out, const McapChannel& channel) {
  const size_t content = mcap::beginRecord(out, mcap::op::kChannel);
  mcap::putU16(out, channel.id);
  mcap::putU16(out, channel.schemaId);
  mcap::putStr(out, channel.topic);
  mcap::putStr(out, channel.messageEncoding);
  uint32_t mapBytes = 0;
  for (const auto& [key, value] : channel.metadata) {
    mapBytes += static_cast<uint32_t>(8 + key.size() + value.size());
  }
  mcap::putU32(out, mapBytes);
  for (const auto& [key, value] : channel.metadata) {
    mcap::putStr(out, key);
    mcap::putStr(out, value);
  }
  mcap::endRecord(out, content);
}

std::string McapWriter::write(uint16_t channelId, uint32_t sequence, uint64_t logTimeNs, uint64_t publishTimeNs,
                              const uint8_t* data, size_t size) {
  if (!file_) return "McapWriter: not open";
  if (!error_.empty()) return error_;
  if (channelId == 0 || channelId > channels_.size()) {
    return "McapWriter: unknown channel id " + std::to_string(channelId);
  }
  if (data == nullptr && size > 0) return "McapWriter: null data with non-zero size";
  try {
    ChannelEntry& entry = channels_[channelId - 1];
    // A channel's Schema and Channel records go into the chunk of its first message.
    scratch_.clear();
    const uint16_t schemaId = entry.channel.schemaId;
    SchemaEntry* schema = schemaId != 0 ? &schemas_[schemaId - 1] : nullptr;
    if (!entry.written) {
      if (schema != nullptr && !schema->written) appendSchema(scratch_, schema->schema);
      appendChannel(scratch_, entry.channel);
    }
    const uint64_t recordSize = mcap::kRecordHeaderSize + mcap::kMessageFixedSize + size;
    if (!chunk_.empty() && chunk_.size() + scratch_.size() + recordSize > kChunkSize) {
      if (std::string err = flushChunk(); !err.empty()) return err;
    }
    chunk_.insert(chunk_.end(), scratch_.begin(), scratch_.end());
    if (schema != nullptr) schema->written = true;
    entry.written = true;

    // Message (op=0x05): channel_id u16, sequence u32, log_time u64, publish_time u64, data.
    const uint64_t offsetInChunk = chunk_.size();
    const size_t content = mcap::beginRecord(chunk_, mcap::op::kMessage);
    mcap::putU16(chunk_, channelId);
    mcap::putU32(chunk_, sequence);
    mcap::putU64(chunk_, logTimeNs);
    mcap::putU64(chunk_, publishTimeNs);
    mcap::putBytes(chunk_, data, size);
    mcap::endRecord(chunk_, content);

    const bool firstInChunk = chunkMessageIndex_.empty();
    chunkMessageIndex_[channelId].emplace_back(logTimeNs, offsetInChunk);
    chunkStartNs_ = firstInChunk ? logTimeNs : std::min(chunkStartNs_, logTimeNs);
    chunkEndNs_ = firstInChunk ? logTimeNs : std::max(chunkEndNs_, logTimeNs);
    messageStartNs_ = messageCount_ == 0 ? logTimeNs : std::min(messageStartNs_, logTimeNs);
    messageEndNs_ = messageCount_ == 0 ? logTimeNs : std::max(messageEndNs_, logTimeNs);
    ++messageCount_;
    ++entry.messageCount;
    if (chunk_.size() >= kChunkSize) return flushChunk();
    return {};
  } catch (const std::exception& e) {
    return fail(std::string("write failed: ") + e.what());
  }
}

// Chunk (op=0x06), then one MessageIndex (op=0x07) per channel with messages in it.
std::string McapWriter::flushChunk() {
  if (chunk_.empty()) return {};
  std::vector<uint8_t> head;  // not scratch_: write() holds pending records there
  mcap::putU8(head, mcap::op::kChunk);
  mcap::putU64(head, 8 + 8 + 8 + 4 + 4 + 8 + uint64_t{chunk_.size()});
  mcap::putU64(head, chunkStartNs_);
  mcap::putU64(head, chunkEndNs_);
  mcap::putU64(head, chunk_.size());                              // uncompressed_size
  mcap::putU32(head, mcap::crc32(chunk_.data(), chunk_.size()));  // uncompressed_crc
  mcap::putStr(head, "");                                         // compression: none
  mcap::putU64(head, chunk_.size());                              // records length
  McapChunkIndex index;
  index.chunkStartOffset = offset_;
  if (std::string err = emit(head); !err.empty()) return err;
  if (std::string err = emit(chunk_); !err.empty()) return err;
  index.chunkLength = offset_ - index.chunkStartOffset;

  head.clear();
  for (const auto& [channelId, entries] : chunkMessageIndex_) {
    index.messageIndexOffsets[channelId] = offset_ + head.size();
    const size_t content = mcap::beginRecord(head, mcap::op::kMessageIndex);
    mcap::putU16(head, channelId);
    mcap::putU32(head, static_cast<uint32_t>(entries.size() * 16));  // Array<Tuple<u64, u64>>
    for (const auto& [logTime, offset] : entries) {
      mcap::putU64(head, logTime);
      mcap::putU64(head, offset);
    }
    mcap::endRecord(head, content);
  }
  if (std::string err = emit(head); !err.empty()) return err;
  index.messageIndexLength = head.size();
  index.messageStartTimeNs = chunkStartNs_;
  index.messageEndTimeNs = chunkEndNs_;
  index.compression = "";
  index.compressedSize = chunk_.size();
  index.uncompressedSize = chunk_.size();
  chunkIndexes_.push_back(std::move(index));

  chunk_.clear();
  if (chunk_.capacity() > 4 * kChunkSize) std::vector<uint8_t>().swap(chunk_);  // after a huge one
  chunkMessageIndex_.clear();
  chunkStartNs_ = chunkEndNs_ = 0;
  return {};
}

std::string McapWriter::finish() {
  if (std::string err = flushChunk(); !err.empty()) return err;
  // Schemas and channels without messages: bare records at the end of the data section, so that
  // the summary copies below duplicate data-section records as the spec requires.
  std::vector<uint8_t> bytes;
  for (SchemaEntry& s : schemas_) {
    if (!s.written) appendSchema(bytes, s.schema);
    s.written = true;
  }
  for (ChannelEntry& c : channels_) {
    if (!c.written) appendChannel(bytes, c.channel);
    c.written = true;
  }
  if (std::string err = emit(bytes); !err.empty()) return err;

  // DataEnd (op=0x0F): data_section_crc = CRC-32 of every byte before this record, from the
  // leading magic on (as the reference writers compute it).
  bytes.clear();
  size_t content = mcap::beginRecord(bytes, mcap::op::kDataEnd);
  mcap::putU32(bytes, crc_.value());
  mcap::endRecord(bytes, content);
  if (std::string err = emit(bytes); !err.empty()) return err;

  // Summary section, grouped by opcode; the summary CRC starts here.
  crc_.reset();
  const uint64_t summaryStart = offset_;
  struct Group {
    uint8_t opcode;
    uint64_t start;
    uint64_t length;
  };
  std::vector<Group> groups;
  const auto emitGroup = [&](uint8_t opcode) -> std::string {
    if (bytes.empty()) return {};
    groups.push_back({opcode, offset_, bytes.size()});
    std::string err = emit(bytes);
    bytes.clear();
    return err;
  };
  bytes.clear();
  for (const SchemaEntry& s : schemas_) appendSchema(bytes, s.schema);
  if (std::string err = emitGroup(mcap::op::kSchema); !err.empty()) return err;
  for (const ChannelEntry& c : channels_) appendChannel(bytes, c.channel);
  if (std::string err = emitGroup(mcap::op::kChannel); !err.empty()) return err;

  // Statistics (op=0x0B); channel_message_counts lists every channel, 0 for silent ones.
  content = mcap::beginRecord(bytes, mcap::op::kStatistics);
  mcap::putU64(bytes, messageCount_);
  mcap::putU16(bytes, static_cast<uint16_t>(schemas_.size()));
  mcap::putU32(bytes, static_cast<uint32_t>(channels_.size()));
  mcap::putU32(bytes, 0);  // attachment_count
  mcap::putU32(bytes, 0);  // metadata_count
  mcap::putU32(bytes, static_cast<uint32_t>(chunkIndexes_.size()));
  mcap::putU64(bytes, messageStartNs_);
  mcap::putU64(bytes, messageEndNs_);
  mcap::putU32(bytes, static_cast<uint32_t>(channels_.size() * 10));
  for (const ChannelEntry& c : channels_) {
    mcap::putU16(bytes, c.channel.id);
    mcap::putU64(bytes, c.messageCount);
  }
  mcap::endRecord(bytes, content);
  if (std::string err = emitGroup(mcap::op::kStatistics); !err.empty()) return err;

  // Chunk Index (op=0x08), one per chunk.
  for (const McapChunkIndex& ci : chunkIndexes_) {
    content = mcap::beginRecord(bytes, mcap::op::kChunkIndex);
    mcap::putU64(bytes, ci.messageStartTimeNs);
    mcap::putU64(bytes, ci.messageEndTimeNs);
    mcap::putU64(bytes, ci.chunkStartOffset);
    mcap::putU64(bytes, ci.chunkLength);
    mcap::putU32(bytes, static_cast<uint32_t>(ci.messageIndexOffsets.size() * 10));
    for (const auto& [channelId, offset] : ci.messageIndexOffsets) {
      mcap::putU16(bytes, channelId);
      mcap::putU64(bytes, offset);
    }
    mcap::putU64(bytes, ci.messageIndexLength);
    mcap::putStr(bytes, ci.compression);
    mcap::putU64(bytes, ci.compressedSize);
    mcap::putU64(bytes, ci.uncompressedSize);
    mcap::endRecord(bytes, content);
  }
  if (std::string err = emitGroup(mcap::op::kChunkIndex); !err.empty()) return err;

  // Summary Offset section (op=0x0E): group_opcode u8, group_start u64, group_length u64.
  const uint64_t summaryOffsetStart = offset_;
  for (const Group& g : groups) {
    content = mcap::beginRecord(bytes, mcap::op::kSummaryOffset);
    mcap::putU8(bytes, g.opcode);
    mcap::putU64(bytes, g.start);
    mcap::putU64(bytes, g.length);
    mcap::endRecord(bytes, content);
  }
  // Footer (op=0x02): summary_start, summary_offset_start, summary_crc = CRC-32 from the start of
  // the summary section through summary_offset_start (Footer opcode and length included).
  mcap::putU8(bytes, mcap::op::kFooter);
  mcap::putU64(bytes, mcap::kFooterContentSize);
  mcap::putU64(bytes, summaryStart);
  mcap::putU64(bytes, summaryOffsetStart);
  if (std::string err = emit(bytes); !err.empty()) return err;
  bytes.clear();
  mcap::putU32(bytes, crc_.value());
  mcap::putBytes(bytes, mcap::kMagic.data(), mcap::kMagic.size());
  return emit(bytes);
}

std::string McapWriter::close() {
  if (!file_) return "McapWriter: not open";
  std::string err = error_;
  if (err.empty()) {
    try {
      err = finish();
    } catch (const std::exception& e) {
      err = fail(std::string("close failed: ") + e.what());
    }
  }
  if (err.empty() && std::fflush(file_.get()) != 0) err = fail("flush failed: " + errnoText());
  if (err.empty() && ::fsync(fileno(file_.get())) != 0) err = fail("fsync failed: " + errnoText());
  std::FILE* f = file_.release();
  if (std::fclose(f) != 0 && err.empty()) err = fail("close failed: " + errnoText());
  if (err.empty()) {
    if (std::string e = formats::commitPart(partPath_, path_); !e.empty()) err = "McapWriter: " + e;
  }
  reset();
  return err;
}

}  // namespace explorb::gs
