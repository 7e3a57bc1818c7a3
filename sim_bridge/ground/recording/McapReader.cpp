// McapReader: see McapReader.hpp. Record layouts follow https://mcap.dev/spec ("Records").
#include "sim_bridge/ground/recording/McapReader.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <exception>

#include <sys/types.h>  // off_t for fseeko

#include "sim_bridge/ground/recording/McapFormat.hpp"

namespace explorb::gs {
namespace {

using mcap::Cursor;
using mcap::le32;
using mcap::le64;
using mcap::opName;

std::string num(uint64_t v) { return std::to_string(v); }

std::string hex32(uint32_t v) {
  std::array<char, 11> buf{};
  std::snprintf(buf.data(), buf.size(), "0x%08X", v);
  return buf.data();
}

std::string hex8(uint8_t v) {
  std::array<char, 5> buf{};
  std::snprintf(buf.data(), buf.size(), "0x%02X", v);
  return buf.data();
}

std::string truncated(uint64_t offset, uint8_t opcode, uint64_t length, uint64_t remaining) {
  return "truncated record at byte offset " + num(offset) + " (" + opName(opcode) + " declares " + num(length) +
         " content bytes, only " + num(remaining) + " remain)";
}

}  // namespace

void McapReader::close() noexcept {
  file_.reset();
  fileSize_ = 0;
  profile_.clear();
  library_.clear();
  schemas_.clear();
  channels_.clear();
  hasStatistics_ = false;
  statistics_ = McapStatistics{};
  chunkIndexes_.clear();
  entries_.clear();
  cursor_ = 0;
  error_.clear();
  sawHeader_ = sawDataEnd_ = false;
  dataEndEnd_ = 0;
}

std::string McapReader::open(const std::string& path) {
  close();
  std::string err;
  try {
    file_.reset(std::fopen(path.c_str(), "rb"));
    err = file_ ? scan() : std::string("cannot open: ") + std::strerror(errno);
    if (err.empty()) {
      std::stable_sort(entries_.begin(), entries_.end(),
                       [](const Entry& a, const Entry& b) { return a.logTimeNs < b.logTimeNs; });
    }
  } catch (const std::exception& e) {
    err = std::string("cannot read: ") + e.what();
  }
  if (err.empty()) return {};
  close();
  return path + ": " + err;
}

std::string McapReader::readAt(uint64_t offset, uint8_t* out, size_t size) {
  if (::fseeko(file_.get(), static_cast<off_t>(offset), SEEK_SET) != 0 ||
      std::fread(out, 1, size, file_.get()) != size) {
    return "read of " + num(size) + " bytes at byte offset " + num(offset) + " failed";
  }
  return {};
}

std::string McapReader::scan() {
  std::FILE* f = file_.get();
  if (::fseeko(f, 0, SEEK_END) != 0) return "cannot seek: " + std::string(std::strerror(errno));
  fileSize_ = static_cast<uint64_t>(::ftello(f));
  std::array<uint8_t, 8> magic{};
  const size_t magicBytes = static_cast<size_t>(std::min<uint64_t>(fileSize_, magic.size()));
  if (std::string err = readAt(0, magic.data(), magicBytes); !err.empty()) return err;
  if (std::memcmp(magic.data(), mcap::kMagic.data(), magicBytes) == 0 && magicBytes < 8) {
    return "truncated file: " + num(fileSize_) + " bytes, shorter than the 8-byte magic";
  }
  if (std::memcmp(magic.data(), mcap::kMagic.data(), 5) == 0 && magic[5] != mcap::kMagic[5]) {
    return "unsupported MCAP major version " + hex8(magic[5]) + " at byte offset 5 (only '0')";
  }
  if (std::memcmp(magic.data(), mcap::kMagic.data(), 8) != 0) {
    return "bad magic at byte offset 0: not an MCAP file (expected 89 4D 43 41 50 30 0D 0A)";
  }
  mcap::Crc32 dataCrc;  // data section CRC: every byte before DataEnd, leading magic included
  dataCrc.update(magic.data(), magic.size());
  std::vector<uint8_t> content;
  for (uint64_t pos = 8;;) {
    const uint64_t remaining = fileSize_ - pos;
    if (remaining == 0) {
      return "truncated file: it ends at byte offset " + num(pos) + " without a Footer record";
    }
    if (remaining < mcap::kRecordHeaderSize) {
      return "truncated record at byte offset " + num(pos) + " (only " + num(remaining) +
             " of the 9 record header bytes remain)";
    }
    std::array<uint8_t, 9> head{};
    if (std::fread(head.data(), 1, head.size(), f) != head.size()) {
      return "read failed at byte offset " + num(pos);
    }
    const uint8_t opcode = head[0];
    const uint64_t length = le64(head.data() + 1);
    if (length > remaining - mcap::kRecordHeaderSize) {
      return truncated(pos, opcode, length, remaining - mcap::kRecordHeaderSize);
    }
    if (!sawHeader_ && opcode != mcap::op::kHeader) {
      return "the first record (byte offset 8) is " + std::string(opName(opcode)) + " (" + hex8(opcode) +
             "), expected a Header (0x01)";
    }
    content.resize(static_cast<size_t>(length));
    if (length > 0 && std::fread(content.data(), 1, content.size(), f) != content.size()) {
      return "read failed at byte offset " + num(pos + 9);
    }
    if (opcode == mcap::op::kFooter) return handleFooter(pos, content.data(), length);
    if (!sawDataEnd_ && opcode == mcap::op::kDataEnd && length >= 4) {
      const uint32_t stored = le32(content.data());
      if (stored != 0 && stored != dataCrc.value()) {
        return "data section CRC mismatch: DataEnd at byte offset " + num(pos) + " stores " + hex32(stored) +
               ", the data section hashes to " + hex32(dataCrc.value());
      }
    } else if (!sawDataEnd_) {
      dataCrc.update(head.data(), head.size());
      dataCrc.update(content);
    }
    if (std::string err = handleRecord(opcode, pos, content.data(), length, false); !err.empty()) {
      return err;
    }
    pos += mcap::kRecordHeaderSize + length;
  }
}

std::string McapReader::handleRecord(uint8_t opcode, uint64_t recordOffset, const uint8_t* content, uint64_t length,
                                     bool inChunk) {
  Cursor c(content, length);
  const std::string where = std::string(opName(opcode)) + " record at byte offset " + num(recordOffset);
  const auto malformed = [&](const char* what) { return "malformed " + where + ": " + what; };
  if (inChunk && (opcode == mcap::op::kHeader || opcode == mcap::op::kFooter || opcode == mcap::op::kChunk ||
                  opcode == mcap::op::kDataEnd)) {
    return where + " is not allowed inside a chunk";
  }
  switch (opcode) {
    case mcap::op::kHeader:
      if (sawHeader_) return "unexpected second " + where;
      if (!c.str(profile_) || !c.str(library_)) return malformed("profile/library overrun it");
      sawHeader_ = true;
      return {};
    case mcap::op::kSchema: {
      McapSchema s;
      if (!c.uint(s.id) || !c.str(s.name) || !c.str(s.encoding) || !c.str(s.data)) {
        return malformed("fields overrun it");
      }
      if (s.id != 0) schemas_.try_emplace(s.id, std::move(s));  // id 0 is invalid: ignored
      return {};
    }
    case mcap::op::kChannel: {
      McapChannel ch;
      if (!c.uint(ch.id) || !c.uint(ch.schemaId) || !c.str(ch.topic) || !c.str(ch.messageEncoding) ||
          !readStringMap(c, ch.metadata)) {
        return malformed("fields overrun it");
      }
      channels_.try_emplace(ch.id, std::move(ch));
      return {};
    }
    case mcap::op::kMessage: {
      if (sawDataEnd_) return where + " follows the DataEnd record";
      Entry e{};
      if (!c.uint(e.channelId) || !c.uint(e.sequence) || !c.uint(e.logTimeNs) || !c.uint(e.publishTimeNs)) {
        return malformed("shorter than its 22 fixed bytes");
      }
      if (channels_.count(e.channelId) == 0) {
        return where + " refers to channel id " + num(e.channelId) + ", which no earlier Channel record defines";
      }
      e.dataOffset = recordOffset + mcap::kRecordHeaderSize + mcap::kMessageFixedSize;
      e.dataSize = length - mcap::kMessageFixedSize;
      entries_.push_back(e);
      return {};
    }
    case mcap::op::kChunk:
      if (sawDataEnd_) return where + " follows the DataEnd record";
      return handleChunk(recordOffset, content, length);
    case mcap::op::kDataEnd:
      if (sawDataEnd_) return "unexpected second " + where;
      if (length < 4) return malformed("shorter than 4 bytes");
      sawDataEnd_ = true;
      dataEndEnd_ = recordOffset + mcap::kRecordHeaderSize + length;
      return {};
    case mcap::op::kStatistics: {
      if (inChunk) return {};
      McapStatistics s;
      if (!c.uint(s.messageCount) || !c.uint(s.schemaCount) || !c.uint(s.channelCount) || !c.uint(s.attachmentCount) ||
          !c.uint(s.metadataCount) || !c.uint(s.chunkCount) || !c.uint(s.messageStartTimeNs) ||
          !c.uint(s.messageEndTimeNs) || !readIdMap(c, s.channelMessageCounts)) {
        return malformed("fields overrun it");
      }
      statistics_ = std::move(s);
      hasStatistics_ = true;
      return {};
    }
    case mcap::op::kChunkIndex: {
      if (inChunk) return {};
      McapChunkIndex ci;
      if (!c.uint(ci.messageStartTimeNs) || !c.uint(ci.messageEndTimeNs) || !c.uint(ci.chunkStartOffset) ||
          !c.uint(ci.chunkLength) || !readIdMap(c, ci.messageIndexOffsets) || !c.uint(ci.messageIndexLength) ||
          !c.str(ci.compression) || !c.uint(ci.compressedSize) || !c.uint(ci.uncompressedSize)) {
        return malformed("fields overrun it");
      }
      chunkIndexes_.push_back(std::move(ci));
      return {};
    }
    default:  // MessageIndex, Attachment(Index), Metadata(Index), SummaryOffset, extensions
      return {};
  }
}

// Chunk (op=0x06): message_start_time, message_end_time, uncompressed_size u64,
// uncompressed_crc u32, compression String, records (uint64 length-prefixed).
std::string McapReader::handleChunk(uint64_t recordOffset, const uint8_t* content, uint64_t length) {
  Cursor c(content, length);
  const std::string where = "Chunk at byte offset " + num(recordOffset);
  uint64_t startNs = 0;
  uint64_t endNs = 0;
  uint64_t uncompressedSize = 0;
  uint32_t storedCrc = 0;
  std::string compression;
  uint64_t recordsLength = 0;
  if (!c.uint(startNs) || !c.uint(endNs) || !c.uint(uncompressedSize) || !c.uint(storedCrc) || !c.str(compression) ||
      !c.uint(recordsLength)) {
    return "malformed " + where + ": fields overrun it";
  }
  if (!compression.empty()) {
    return "chunk compression '" + compression + "' is not supported (" + where +
           "; only uncompressed chunks can be read)";
  }
  if (recordsLength > length - c.pos()) {
    return "malformed " + where + ": its records (" + num(recordsLength) + " bytes) overrun it";
  }
  if (uncompressedSize != recordsLength) {
    return "malformed " + where + ": uncompressed_size " + num(uncompressedSize) +
           " differs from the records' length " + num(recordsLength);
  }
  const uint8_t* records = content + c.pos();
  const uint64_t recordsOffset = recordOffset + mcap::kRecordHeaderSize + c.pos();
  if (storedCrc != 0) {
    const uint32_t computed = mcap::crc32(records, static_cast<size_t>(recordsLength));
    if (computed != storedCrc) {
      return "CRC mismatch in " + where + ": uncompressed_crc is " + hex32(storedCrc) + ", the records hash to " +
             hex32(computed);
    }
  }
  for (uint64_t p = 0; p < recordsLength;) {
    const uint64_t remaining = recordsLength - p;
    if (remaining < mcap::kRecordHeaderSize) {
      return "truncated record at byte offset " + num(recordsOffset + p) + " inside the " + where;
    }
    const uint8_t opcode = records[p];
    const uint64_t inner = le64(records + p + 1);
    if (inner > remaining - mcap::kRecordHeaderSize) {
      return truncated(recordsOffset + p, opcode, inner, remaining - mcap::kRecordHeaderSize) + " inside the " + where;
    }
    std::string err = handleRecord(opcode, recordsOffset + p, records + p + mcap::kRecordHeaderSize, inner, true);
    if (!err.empty()) return err;
    p += mcap::kRecordHeaderSize + inner;
  }
  return {};
}

// Footer (op=0x02): summary_start u64, summary_offset_start u64, summary_crc u32; then the magic.
std::string McapReader::handleFooter(uint64_t recordOffset, const uint8_t* content, uint64_t length) {
  const std::string where = "Footer at byte offset " + num(recordOffset);
  Cursor c(content, length);
  uint64_t summaryStart = 0;
  uint64_t summaryOffsetStart = 0;
  uint32_t summaryCrc = 0;
  if (!c.uint(summaryStart) || !c.uint(summaryOffsetStart) || !c.uint(summaryCrc)) {
    return "malformed " + where + ": " + num(length) + " content bytes, expected 20";
  }
  const uint64_t end = recordOffset + mcap::kRecordHeaderSize + length;
  const uint64_t after = fileSize_ - end;
  if (after < mcap::kMagic.size()) {
    return "truncated file: the closing magic at byte offset " + num(end) + " is cut off (" + num(after) +
           " of 8 bytes)";
  }
  std::array<uint8_t, 8> magic{};
  if (std::string err = readAt(end, magic.data(), magic.size()); !err.empty()) return err;
  if (magic != mcap::kMagic) return "bad magic at byte offset " + num(end) + " (closing magic)";
  if (after > mcap::kMagic.size()) {
    return num(after - 8) + " unexpected bytes after the closing magic at byte offset " + num(end);
  }
  if (summaryStart != 0 && (!sawDataEnd_ || summaryStart != dataEndEnd_)) {
    return where + ": summary_start " + num(summaryStart) + " does not point just past a DataEnd record";
  }
  const uint64_t lowest = std::max<uint64_t>(summaryStart, 8);
  if (summaryOffsetStart != 0 && (summaryOffsetStart < lowest || summaryOffsetStart > recordOffset)) {
    return where + ": summary_offset_start " + num(summaryOffsetStart) + " is out of range";
  }
  if (summaryCrc == 0) return {};
  // summary_crc covers the summary (or, without one, the summary offsets, or else just the
  // Footer) up to and including the Footer's summary_offset_start field.
  const uint64_t from = summaryStart != 0 ? summaryStart : summaryOffsetStart != 0 ? summaryOffsetStart : recordOffset;
  mcap::Crc32 crc;
  std::vector<uint8_t> block(64 * 1024);
  for (uint64_t p = from; p < recordOffset;) {
    const size_t n = static_cast<size_t>(std::min<uint64_t>(block.size(), recordOffset - p));
    if (std::string err = readAt(p, block.data(), n); !err.empty()) return err;
    crc.update(block.data(), n);
    p += n;
  }
  std::vector<uint8_t> head;
  mcap::putU8(head, mcap::op::kFooter);
  mcap::putU64(head, length);
  mcap::putBytes(head, content, 16);
  crc.update(head);
  if (crc.value() != summaryCrc) {
    return "summary CRC mismatch: " + where + " stores " + hex32(summaryCrc) + ", the summary hashes to " +
           hex32(crc.value());
  }
  return {};
}

bool McapReader::next(Message& out) {
  if (!file_ || cursor_ >= entries_.size()) return false;
  try {
    const Entry& e = entries_[cursor_];
    out.data.resize(static_cast<size_t>(e.dataSize));
    if (e.dataSize > 0) {
      if (std::string err = readAt(e.dataOffset, out.data.data(), out.data.size()); !err.empty()) {
        error_ = err;
        return false;
      }
    }
    out.channelId = e.channelId;
    out.sequence = e.sequence;
    out.logTimeNs = e.logTimeNs;
    out.publishTimeNs = e.publishTimeNs;
    ++cursor_;
    return true;
  } catch (const std::exception& ex) {
    error_ = std::string("cannot read message: ") + ex.what();
    return false;
  }
}

}  // namespace explorb::gs
