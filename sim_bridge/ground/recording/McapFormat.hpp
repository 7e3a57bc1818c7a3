// MCAP format constants and byte-level helpers shared by McapWriter and McapReader.
//
// Specification: https://mcap.dev/spec (format version "0", magic "\x89MCAP0\r\n").
// Every integer is little-endian; a String is a uint32 byte length then the bytes; a Map is a
// uint32 byte length then key/value entries; a record is <opcode u8><content length u64><content>.
// Internal to sim_bridge/ground/recording: the public API is McapWriter.hpp / McapReader.hpp.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace explorb::gs::mcap {

inline constexpr std::array<uint8_t, 8> kMagic{0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

// Record opcodes (spec "Records").
namespace op {
inline constexpr uint8_t kHeader = 0x01;
inline constexpr uint8_t kFooter = 0x02;
inline constexpr uint8_t kSchema = 0x03;
inline constexpr uint8_t kChannel = 0x04;
inline constexpr uint8_t kMessage = 0x05;
inline constexpr uint8_t kChunk = 0x06;
inline constexpr uint8_t kMessageIndex = 0x07;
inline constexpr uint8_t kChunkIndex = 0x08;
inline constexpr uint8_t kAttachment = 0x09;
inline constexpr uint8_t kAttachmentIndex = 0x0A;
inline constexpr uint8_t kStatistics = 0x0B;
inline constexpr uint8_t kMetadata = 0x0C;
inline constexpr uint8_t kMetadataIndex = 0x0D;
inline constexpr uint8_t kSummaryOffset = 0x0E;
inline constexpr uint8_t kDataEnd = 0x0F;
}  // namespace op

inline constexpr uint64_t kRecordHeaderSize = 9;    // opcode + uint64 content length
inline constexpr uint64_t kMessageFixedSize = 22;   // channel_id, sequence, log_time, publish_time
inline constexpr uint64_t kFooterContentSize = 20;  // summary_start, summary_offset_start, crc

constexpr const char* opName(uint8_t opcode) {
  constexpr std::array<const char*, 16> kNames{"opcode 0x00", "Header",        "Footer",          "Schema",
                                               "Channel",     "Message",       "Chunk",           "MessageIndex",
                                               "ChunkIndex",  "Attachment",    "AttachmentIndex", "Statistics",
                                               "Metadata",    "MetadataIndex", "SummaryOffset",   "DataEnd"};
  return opcode < kNames.size() ? kNames[opcode] : "unknown record";
}

// CRC-32 as zlib computes it (IEEE 802.3, reflected polynomial 0xEDB88320, initial value and
// final XOR 0xFFFFFFFF): crc32("123456789") == 0xCBF43926. Table-driven, 8 bytes per step
// ("slicing-by-8") so that checking every byte of a recording stays cheap.
using CrcTables = std::array<std::array<uint32_t, 256>, 8>;

constexpr CrcTables makeCrcTables() {
  CrcTables t{};
  for (uint32_t i = 0; i < 256; ++i) {
    uint32_t c = i;
    for (int bit = 0; bit < 8; ++bit) c = (c & 1U) != 0 ? 0xEDB88320U ^ (c >> 1) : c >> 1;
    t[0][i] = c;
  }
  for (size_t k = 1; k < 8; ++k) {
    for (size_t i = 0; i < 256; ++i) t[k][i] = (t[k - 1][i] >> 8) ^ t[0][t[k - 1][i] & 0xFFU];
  }
  return t;
}

inline constexpr CrcTables kCrcTables = makeCrcTables();

class Crc32 {
 public:
  void update(const uint8_t* data, size_t size) noexcept {
    uint32_t c = state_;
    const auto& t = kCrcTables;
    for (; size >= 8; data += 8, size -= 8) {
      const uint32_t lo =
          c ^ (uint32_t{data[0]} | uint32_t{data[1]} << 8 | uint32_t{data[2]} << 16 | uint32_t{data[3]} << 24);
      c = t[7][lo & 0xFFU] ^ t[6][(lo >> 8) & 0xFFU] ^ t[5][(lo >> 16) & 0xFFU] ^ t[4][lo >> 24] ^ t[3][data[4]] ^
          t[2][data[5]] ^ t[1][data[6]] ^ t[0][data[7]];
    }
    for (; size > 0; ++data, --size) c = t[0][(c ^ *data) & 0xFFU] ^ (c >> 8);
    state_ = c;
  }
  void update(const std::vector<uint8_t>& bytes) noexcept { update(bytes.data(), bytes.size()); }
  uint32_t value() const noexcept { return state_ ^ 0xFFFFFFFFU; }
  void reset() noexcept { state_ = 0xFFFFFFFFU; }

 private:
  uint32_t state_ = 0xFFFFFFFFU;
};

inline uint32_t crc32(const uint8_t* data, size_t size) noexcept {
  Crc32 crc;
  crc.update(data, size);
  return crc.value();
}

// Little-endian serialisation into a byte vector.
inline void putU8(std::vector<uint8_t>& out, uint8_t v) { out.push_back(v); }
inline void putU16(std::vector<uint8_t>& out, uint16_t v) {
  for (int i = 0; i < 2; ++i) out.push_back(static_cast<uint8_t>(v >> (8 * i)));
}
inline void putU32(std::vector<uint8_t>& out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<uint8_t>(v >> (8 * i)));
}
inline void putU64(std::vector<uint8_t>& out, uint64_t v) {
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<uint8_t>(v >> (8 * i)));
}
inline void putBytes(std::vector<uint8_t>& out, const uint8_t* data, size_t size) {
  if (size > 0) out.insert(out.end(), data, data + size);
}
inline void putStr(std::vector<uint8_t>& out, std::string_view s) {  // caller checks size < 4 GiB
  putU32(out, static_cast<uint32_t>(s.size()));
  for (const char ch : s) out.push_back(static_cast<uint8_t>(ch));
}

// Appends <opcode><length placeholder>; returns where the content starts, for endRecord().
inline size_t beginRecord(std::vector<uint8_t>& out, uint8_t opcode) {
  putU8(out, opcode);
  putU64(out, 0);
  return out.size();
}
inline void endRecord(std::vector<uint8_t>& out, size_t contentStart) {
  const uint64_t length = out.size() - contentStart;
  for (size_t i = 0; i < 8; ++i) {
    out[contentStart - 8 + i] = static_cast<uint8_t>(length >> (8 * i));
  }
}

// Little-endian reads.
inline uint32_t le32(const uint8_t* p) {
  return uint32_t{p[0]} | uint32_t{p[1]} << 8 | uint32_t{p[2]} << 16 | uint32_t{p[3]} << 24;
}

inline uint64_t le64(const uint8_t* p) {
  uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

// Bounds-checked little-endian reads over one record's content (reader side).
class Cursor {
 public:
  Cursor() = default;
  Cursor(const uint8_t* data, uint64_t size) : data_(data), size_(size) {}

  template <typename T>
  bool uint(T& v) {
    if (size_ - pos_ < sizeof(T)) return false;
    uint64_t x = 0;
    for (size_t i = 0; i < sizeof(T); ++i) x |= uint64_t{data_[pos_ + i]} << (8 * i);
    v = static_cast<T>(x);
    pos_ += sizeof(T);
    return true;
  }
  bool str(std::string& s) {  // String: uint32 length + bytes
    Cursor inner;
    if (!sub(inner)) return false;
    s.assign(reinterpret_cast<const char*>(inner.data_), inner.size_);
    return true;
  }
  bool sub(Cursor& inner) {  // uint32 byte-length-prefixed Map or Array
    uint32_t length = 0;
    if (!uint(length) || size_ - pos_ < length) return false;
    inner = Cursor(data_ + pos_, length);
    pos_ += length;
    return true;
  }
  bool empty() const { return pos_ == size_; }
  uint64_t pos() const { return pos_; }

 private:
  const uint8_t* data_ = nullptr;
  uint64_t size_ = 0;
  uint64_t pos_ = 0;
};

inline bool readStringMap(Cursor& c, std::map<std::string, std::string>& out) {
  Cursor m;
  if (!c.sub(m)) return false;
  while (!m.empty()) {
    std::string key;
    std::string value;
    if (!m.str(key) || !m.str(value)) return false;
    out[std::move(key)] = std::move(value);
  }
  return true;
}

inline bool readIdMap(Cursor& c, std::map<uint16_t, uint64_t>& out) {
  Cursor m;
  if (!c.sub(m)) return false;
  while (!m.empty()) {
    uint16_t key = 0;
    uint64_t value = 0;
    if (!m.uint(key) || !m.uint(value)) return false;
    out[key] = value;
  }
  return true;
}

}  // namespace explorb::gs::mcap
