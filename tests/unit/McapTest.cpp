// Tests of the MCAP library in sim_bridge/ground/recording (https://mcap.dev/spec, format version "0"):
// round trip, summary consistency, the ".part" rename, corrupted files, and a golden byte layout
// built here independently of the writer, so that the format cannot silently drift.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include "sim_bridge/ground/recording/McapFormat.hpp"
#include "sim_bridge/ground/recording/McapReader.hpp"
#include "sim_bridge/ground/recording/McapWriter.hpp"

namespace explorb::gs {
namespace {

namespace fs = std::filesystem;
using Bytes = std::vector<uint8_t>;

::testing::AssertionResult Contains(const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "\"" << text << "\" does not contain \"" << part << "\"";
}

Bytes readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void writeFile(const std::string& path, const Bytes& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

uint64_t rd(const Bytes& b, size_t at, int size) {  // little-endian read for the checks below
  uint64_t v = 0;
  for (int i = size - 1; i >= 0; --i) v = (v << 8) | b.at(at + static_cast<size_t>(i));
  return v;
}

// Independent serializer for expected bytes and hand-made files: spec "Serialization".
struct Builder {
  Bytes b;
  Builder& u8(uint8_t v) { return b.push_back(v), *this; }
  Builder& u16(uint16_t v) { return le(v, 2); }
  Builder& u32(uint32_t v) { return le(v, 4); }
  Builder& u64(uint64_t v) { return le(v, 8); }
  Builder& le(uint64_t v, int n) {
    for (int i = 0; i < n; ++i) b.push_back(static_cast<uint8_t>(v >> (8 * i)));
    return *this;
  }
  Builder& raw(const Bytes& x) { return b.insert(b.end(), x.begin(), x.end()), *this; }
  Builder& str(const std::string& s) { return u32(static_cast<uint32_t>(s.size())).raw(Bytes(s.begin(), s.end())); }
  Builder& record(uint8_t opcode, const Builder& content) { return u8(opcode).u64(content.b.size()).raw(content.b); }
};
Builder magic() { return Builder{}.raw(Bytes(mcap::kMagic.begin(), mcap::kMagic.end())); }
Builder header(const std::string& profile, const std::string& library) {
  return Builder{}.record(0x01, Builder{}.str(profile).str(library));
}
Builder schemaRec(uint16_t id, const std::string& name, const std::string& enc, const std::string& data) {
  return Builder{}.record(0x03, Builder{}.u16(id).str(name).str(enc).str(data));
}
Builder channelRec(uint16_t id, uint16_t schema, const std::string& topic, const std::string& enc,
                   const std::string& key, const std::string& value) {
  Builder map = Builder{}.str(key).str(value);
  const auto mapSize = static_cast<uint32_t>(map.b.size());
  return Builder{}.record(0x04, Builder{}.u16(id).u16(schema).str(topic).str(enc).u32(mapSize).raw(map.b));
}
Builder messageRec(uint16_t ch, uint32_t seq, uint64_t logT, uint64_t pubT, const Bytes& data) {
  return Builder{}.record(0x05, Builder{}.u16(ch).u32(seq).u64(logT).u64(pubT).raw(data));
}
Builder chunkRec(uint64_t start, uint64_t end, const Bytes& records, const std::string& compression,
                 uint64_t uncompressedSize, uint32_t crc) {
  return Builder{}.record(
      0x06,
      Builder{}.u64(start).u64(end).u64(uncompressedSize).u32(crc).str(compression).u64(records.size()).raw(records));
}
Builder dataEnd(uint32_t crc) { return Builder{}.record(0x0F, Builder{}.u32(crc)); }
Builder footer(uint64_t summaryStart, uint64_t summaryOffsetStart, uint32_t crc) {
  return Builder{}.record(0x02, Builder{}.u64(summaryStart).u64(summaryOffsetStart).u32(crc));
}

Bytes payload(size_t size, uint32_t seed) {  // a CDR-like sample: encapsulation header, then data
  Bytes b(size);
  for (size_t i = 0; i < size; ++i) b[i] = static_cast<uint8_t>((i * 31 + seed * 7) ^ (i >> 9));
  if (size >= 4) b[0] = 0x00, b[1] = 0x01, b[2] = 0x00, b[3] = 0x00;  // CDR little-endian
  return b;
}

struct Sent {
  uint16_t channel;
  uint32_t sequence;
  uint64_t logTime;
  uint64_t publishTime;
  Bytes data;
};

const std::string kStringMsg = "string data\n";
const std::string kImageMsg =
    "std_msgs/Header header\nuint32 height\nuint32 width\nstring encoding\nuint8 is_bigendian\n"
    "uint32 step\nuint8[] data\n"
    "================================================================================\n"
    "MSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id\n";
const std::string kQos = "- history: 3\n  depth: 0\n  reliability: 1\n  durability: 2\n";

// Four channels (one silent, one without schema), messages of 0 B to 3 MiB, log times interleaved.
std::vector<Sent> writeSample(const std::string& path) {
  McapWriter w;
  EXPECT_EQ(w.open(path), "");
  EXPECT_EQ(w.addSchema("std_msgs/msg/String", "ros2msg", kStringMsg), 1);
  EXPECT_EQ(w.addSchema("sensor_msgs/msg/Image", "ros2msg", kImageMsg), 2);
  EXPECT_EQ(w.addChannel(1, "/chatter", "cdr", {{"offered_qos_profiles", kQos}}), 1);
  EXPECT_EQ(w.addChannel(2, "/image", "cdr", {{"offered_qos_profiles", ""}, {"x", "y"}}), 2);
  EXPECT_EQ(w.addChannel(1, "/silent", "cdr"), 3);
  EXPECT_EQ(w.addChannel(0, "/diagnostics", "json"), 4);
  std::vector<Sent> sent;
  const auto send = [&](uint16_t ch, uint32_t seq, uint64_t logT, uint64_t pubT, size_t size) {
    sent.push_back({ch, seq, logT, pubT, payload(size, seq + ch * 1000U)});
    EXPECT_EQ(w.write(ch, seq, logT, pubT, sent.back().data.data(), size), "");
  };
  send(1, 1, 1000, 990, 12);
  send(2, 1, 900, 899, 1536 * 1024 + 13);  // > 1 MiB: closes the open chunk, gets its own
  send(1, 2, 1100, 1100, 0);
  send(4, 1, 1050, 1049, 5);
  send(2, 2, 2000, 1999, 3 * 1024 * 1024 + 7);
  send(1, 3, 1500, 1400, 100);
  send(1, 4, 1500, 1450, 4);  // same log time as the previous one: file order is kept
  send(2, 3, 100, 100, 64 * 1024);
  for (uint32_t i = 0; i < 300; ++i) send(1, 5 + i, 3000 + (i * 7919) % 1000, 1, i % 50);
  EXPECT_EQ(w.close(), "");
  return sent;
}

class McapTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("explorb_mcap_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string file(const std::string& name) const { return (dir_ / name).string(); }
  std::string openError(const Bytes& bytes) {
    writeFile(file("probe.mcap"), bytes);
    McapReader r;
    return r.open(file("probe.mcap"));
  }
  fs::path dir_;
};

TEST(McapCrc32, MatchesZlib) {
  const std::string check = "123456789";
  const std::string fox = "The quick brown fox jumps over the lazy dog";
  EXPECT_EQ(mcap::crc32(nullptr, 0), 0U);
  const auto crcOf = [](const std::string& t) {
    return mcap::crc32(reinterpret_cast<const uint8_t*>(t.data()), t.size());
  };
  EXPECT_EQ(crcOf(check), 0xCBF43926U);
  EXPECT_EQ(crcOf(fox), 0x414FA339U);
  const Bytes data = payload(1000, 3);  // the 8-byte steps against a bit-by-bit CRC, every length
  for (size_t n = 0; n <= 40; ++n) {
    uint32_t c = 0xFFFFFFFFU;
    for (size_t i = 0; i < n; ++i) {
      c ^= data[i];
      for (int k = 0; k < 8; ++k) c = (c & 1U) != 0 ? 0xEDB88320U ^ (c >> 1) : c >> 1;
    }
    mcap::Crc32 split;  // and updates in pieces equal one update
    split.update(data.data(), n / 3);
    split.update(data.data() + n / 3, n - n / 3);
    EXPECT_EQ(mcap::crc32(data.data(), n), ~c) << n;
    EXPECT_EQ(split.value(), ~c) << n;
  }
}

TEST_F(McapTest, RoundTripEveryField) {
  const std::vector<Sent> sent = writeSample(file("rt.mcap"));
  McapReader r;
  ASSERT_EQ(r.open(file("rt.mcap")), "");
  EXPECT_EQ(r.profile(), "ros2");
  EXPECT_EQ(r.library(), "explorb-gs");
  ASSERT_EQ(r.schemas().size(), 2U);
  EXPECT_EQ(r.schemas().at(1).name, "std_msgs/msg/String");
  EXPECT_EQ(r.schemas().at(1).encoding, "ros2msg");
  EXPECT_EQ(r.schemas().at(1).data, kStringMsg);
  EXPECT_EQ(r.schemas().at(2).name, "sensor_msgs/msg/Image");
  EXPECT_EQ(r.schemas().at(2).data, kImageMsg);
  ASSERT_EQ(r.channels().size(), 4U);
  const McapChannel& chatter = r.channels().at(1);
  EXPECT_EQ(chatter.topic, "/chatter");
  EXPECT_EQ(chatter.schemaId, 1);
  EXPECT_EQ(chatter.messageEncoding, "cdr");
  EXPECT_EQ(chatter.metadata, (std::map<std::string, std::string>{{"offered_qos_profiles", kQos}}));
  EXPECT_EQ(r.channels().at(2).metadata.size(), 2U);
  EXPECT_EQ(r.channels().at(3).topic, "/silent");
  EXPECT_EQ(r.channels().at(4).schemaId, 0);
  EXPECT_EQ(r.channels().at(4).messageEncoding, "json");

  std::vector<Sent> expected = sent;
  std::stable_sort(expected.begin(), expected.end(),
                   [](const Sent& a, const Sent& b) { return a.logTime < b.logTime; });
  ASSERT_EQ(r.messageCount(), expected.size());
  McapReader::Message m;
  for (int pass = 0; pass < 2; ++pass, r.rewind()) {
    size_t i = 0;
    for (; r.next(m); ++i) {
      ASSERT_LT(i, expected.size());
      EXPECT_EQ(m.channelId, expected[i].channel) << i;
      EXPECT_EQ(m.sequence, expected[i].sequence) << i;
      EXPECT_EQ(m.logTimeNs, expected[i].logTime) << i;
      EXPECT_EQ(m.publishTimeNs, expected[i].publishTime) << i;
      EXPECT_TRUE(m.data == expected[i].data) << "payload of message " << i;
    }
    EXPECT_EQ(i, expected.size());
    EXPECT_EQ(r.error(), "");
  }
}

TEST_F(McapTest, MagicAndSummaryAreConsistent) {
  const std::vector<Sent> sent = writeSample(file("s.mcap"));
  const Bytes b = readFile(file("s.mcap"));
  ASSERT_GT(b.size(), 16U);
  EXPECT_TRUE(std::equal(mcap::kMagic.begin(), mcap::kMagic.end(), b.begin()));
  EXPECT_TRUE(std::equal(mcap::kMagic.begin(), mcap::kMagic.end(), b.end() - 8));
  McapReader r;
  ASSERT_EQ(r.open(file("s.mcap")), "");
  ASSERT_TRUE(r.hasStatistics());
  const McapStatistics& st = r.statistics();
  std::map<uint16_t, uint64_t> perChannel{{1, 0}, {2, 0}, {3, 0}, {4, 0}};
  for (const Sent& s : sent) ++perChannel[s.channel];
  EXPECT_EQ(st.messageCount, sent.size());
  EXPECT_EQ(st.channelMessageCounts, perChannel);
  EXPECT_EQ(st.schemaCount, 2);
  EXPECT_EQ(st.channelCount, 4U);
  const auto [first, last] =
      std::minmax_element(sent.begin(), sent.end(), [](const Sent& x, const Sent& y) { return x.logTime < y.logTime; });
  EXPECT_EQ(st.messageStartTimeNs, first->logTime);
  EXPECT_EQ(st.messageEndTimeNs, last->logTime);
  EXPECT_GE(st.chunkCount, 5U) << "the > 1 MiB messages must split the chunks";
  ASSERT_EQ(r.chunkIndexes().size(), st.chunkCount);

  std::map<uint16_t, uint64_t> indexed;  // messages listed by the MessageIndex records
  uint64_t previousEnd = 0;
  for (const McapChunkIndex& ci : r.chunkIndexes()) {
    const size_t at = ci.chunkStartOffset;
    ASSERT_EQ(b.at(at), 0x06);
    EXPECT_GE(at, previousEnd);
    EXPECT_EQ(rd(b, at + 1, 8) + 9, ci.chunkLength);
    EXPECT_EQ(rd(b, at + 9, 8), ci.messageStartTimeNs);
    EXPECT_EQ(rd(b, at + 17, 8), ci.messageEndTimeNs);
    EXPECT_EQ(rd(b, at + 25, 8), ci.uncompressedSize);
    EXPECT_EQ(rd(b, at + 37, 4), 0U) << "compression must be \"\"";
    EXPECT_EQ(ci.compression, "");
    EXPECT_EQ(ci.compressedSize, ci.uncompressedSize);
    const size_t records = at + 49;
    EXPECT_EQ(rd(b, at + 41, 8), ci.uncompressedSize);
    EXPECT_EQ(rd(b, at + 33, 4), mcap::crc32(b.data() + records, ci.uncompressedSize));
    uint64_t indexBytes = 0;
    for (const auto& [channel, offset] : ci.messageIndexOffsets) {
      ASSERT_EQ(b.at(offset), 0x07);
      EXPECT_EQ(rd(b, offset + 9, 2), channel);
      const uint64_t entries = rd(b, offset + 11, 4) / 16;
      for (uint64_t e = 0; e < entries; ++e) {
        const uint64_t logT = rd(b, offset + 15 + e * 16, 8);
        const size_t msg = records + rd(b, offset + 23 + e * 16, 8);
        ASSERT_EQ(b.at(msg), 0x05);
        EXPECT_EQ(rd(b, msg + 9, 2), channel);
        EXPECT_EQ(rd(b, msg + 15, 8), logT);
        EXPECT_GE(logT, ci.messageStartTimeNs);
        EXPECT_LE(logT, ci.messageEndTimeNs);
      }
      indexed[channel] += entries;
      indexBytes += rd(b, offset + 1, 8) + 9;
    }
    EXPECT_EQ(ci.messageIndexOffsets.begin()->second, at + ci.chunkLength) << "after the chunk";
    EXPECT_EQ(indexBytes, ci.messageIndexLength);
    previousEnd = at + ci.chunkLength + ci.messageIndexLength;
  }
  perChannel.erase(3);  // silent: no MessageIndex
  EXPECT_EQ(indexed, perChannel);

  // Footer -> SummaryOffset records -> groups of one opcode each, in the summary section.
  const size_t foot = b.size() - 8 - 29;
  ASSERT_EQ(b.at(foot), 0x02);
  const uint64_t summaryStart = rd(b, foot + 9, 8);
  std::vector<uint8_t> groups;
  for (size_t so = rd(b, foot + 17, 8); so < foot; so += 26) {
    ASSERT_EQ(b.at(so), 0x0E);
    groups.push_back(b.at(so + 9));
    const uint64_t start = rd(b, so + 10, 8);
    const uint64_t end = start + rd(b, so + 18, 8);
    EXPECT_GE(start, summaryStart);
    for (uint64_t p = start; p < end; p += 9 + rd(b, p + 1, 8)) EXPECT_EQ(b.at(p), groups.back());
  }
  EXPECT_EQ(groups, (std::vector<uint8_t>{0x03, 0x04, 0x0B, 0x08}));
  EXPECT_EQ(b.at(summaryStart - 13), 0x0F) << "the summary starts right after DataEnd";
}

TEST_F(McapTest, PartFileIsRenamedOnlyByClose) {
  const std::string path = file("part.mcap");
  {
    McapWriter w;
    ASSERT_EQ(w.open(path), "");
    EXPECT_FALSE(fs::exists(path));
    EXPECT_TRUE(fs::exists(path + ".part"));
    const uint16_t schema = w.addSchema("std_msgs/msg/String", "ros2msg", kStringMsg);
    const uint16_t ch = w.addChannel(schema, "/a", "cdr");
    const Bytes data = payload(2 * 1024 * 1024, 1);  // a full chunk reaches the .part file
    ASSERT_EQ(w.write(ch, 1, 5, 5, data.data(), data.size()), "");
    EXPECT_FALSE(fs::exists(path));
    McapReader partial;  // what a crash would leave: a .part without its summary and footer
    EXPECT_TRUE(Contains(partial.open(path + ".part"), "truncated"));
    ASSERT_EQ(w.close(), "");
    EXPECT_TRUE(fs::exists(path));
    EXPECT_FALSE(fs::exists(path + ".part"));
    EXPECT_EQ(w.close(), "McapWriter: not open");
  }
  {
    McapWriter w;  // the destructor finishes an unclosed writer, here one without messages
    ASSERT_EQ(w.open(file("dtor.mcap")), "");
    w.addChannel(w.addSchema("std_msgs/msg/String", "ros2msg", kStringMsg), "/silent", "cdr");
  }
  McapReader r;
  ASSERT_EQ(r.open(file("dtor.mcap")), "");
  EXPECT_EQ(r.messageCount(), 0U);
  EXPECT_EQ(r.channels().at(1).topic, "/silent");
  EXPECT_EQ(r.schemas().size(), 1U);
  EXPECT_EQ(r.statistics().messageCount, 0U);
  EXPECT_EQ(r.statistics().chunkCount, 0U);
  McapReader::Message m;
  EXPECT_FALSE(r.next(m));
  EXPECT_EQ(r.error(), "");
}

TEST_F(McapTest, WriterApiErrors) {
  McapWriter w;
  EXPECT_EQ(w.addSchema("a", "ros2msg", ""), 0);
  EXPECT_EQ(w.addChannel(0, "/a", "cdr"), 0);
  EXPECT_FALSE(w.write(1, 0, 0, 0, nullptr, 0).empty());
  EXPECT_TRUE(Contains(w.open(file("no/such/dir/x.mcap")), "cannot create"));
  ASSERT_EQ(w.open(file("api.mcap")), "");
  EXPECT_TRUE(Contains(w.open(file("api2.mcap")), "already open"));
  const uint16_t s = w.addSchema("a", "ros2msg", "");
  EXPECT_EQ(w.addChannel(static_cast<uint16_t>(s + 1), "/a", "cdr"), 0) << "unknown schema id";
  const uint16_t ch = w.addChannel(s, "/a", "cdr");
  EXPECT_TRUE(Contains(w.write(0, 0, 0, 0, nullptr, 0), "unknown channel id 0"));
  EXPECT_TRUE(Contains(w.write(9, 0, 0, 0, nullptr, 0), "unknown channel id 9"));
  EXPECT_FALSE(w.write(ch, 0, 0, 0, nullptr, 3).empty());
  EXPECT_EQ(w.write(ch, 0, 0, 0, nullptr, 0), "");
  EXPECT_EQ(w.close(), "");
}

// The tiny file of the golden test: one schema, one channel, one message.
Bytes writeTiny(const std::string& path) {
  McapWriter w;
  EXPECT_EQ(w.open(path), "");
  const uint16_t ch =
      w.addChannel(w.addSchema("std_msgs/msg/String", "ros2msg", kStringMsg), "/chatter", "cdr", {{"k", "v"}});
  const Bytes hi{0x00, 0x01, 0x00, 0x00, 0x03, 0x00, 0x00, 0x00, 'h', 'i', 0x00, 0x00};
  EXPECT_EQ(w.write(ch, 7, 1000, 999, hi.data(), hi.size()), "");
  EXPECT_EQ(w.close(), "");
  return readFile(path);
}

TEST_F(McapTest, GoldenByteLayoutOfATinyFile) {
  const Bytes actual = writeTiny(file("tiny.mcap"));
  const Bytes hi{0x00, 0x01, 0x00, 0x00, 0x03, 0x00, 0x00, 0x00, 'h', 'i', 0x00, 0x00};
  const Builder schema = schemaRec(1, "std_msgs/msg/String", "ros2msg", kStringMsg);  // 61 B
  const Builder channel = channelRec(1, 1, "/chatter", "cdr", "k", "v");              // 46 B
  const Builder message = messageRec(1, 7, 1000, 999, hi);                            // at 107 in the chunk's records
  const Bytes records = Builder{}.raw(schema.b).raw(channel.b).raw(message.b).b;
  const uint32_t recordsCrc = mcap::crc32(records.data(), records.size());
  Builder e = magic().raw(header("ros2", "explorb-gs").b);  // Chunk at 39
  e.raw(chunkRec(1000, 1000, records, "", records.size(), recordsCrc).b);
  e.record(0x07, Builder{}.u16(1).u32(16).u64(1000).u64(107));  // MessageIndex at 238
  e.raw(dataEnd(mcap::crc32(e.b.data(), e.b.size())).b);        // DataEnd at 269
  const uint64_t summaryStart = e.b.size();                     // 282
  e.raw(schema.b).raw(channel.b);
  e.record(0x0B, Builder{}.u64(1).u16(1).u32(1).u32(0).u32(0).u32(1).u64(1000).u64(1000).u32(10).u16(1).u64(
                     1));  // Statistics at 389
  e.record(0x08, Builder{}.u64(1000).u64(1000).u64(39).u64(199).u32(10).u16(1).u64(238).u64(31).str("").u64(150).u64(
                     150));                        // ChunkIndex at 454
  const uint64_t summaryOffsetStart = e.b.size();  // 537
  e.record(0x0E, Builder{}.u8(0x03).u64(282).u64(61));
  e.record(0x0E, Builder{}.u8(0x04).u64(343).u64(46));
  e.record(0x0E, Builder{}.u8(0x0B).u64(389).u64(65));
  e.record(0x0E, Builder{}.u8(0x08).u64(454).u64(83));
  e.u8(0x02).u64(20).u64(summaryStart).u64(summaryOffsetStart);  // Footer at 641
  e.u32(mcap::crc32(e.b.data() + summaryStart, e.b.size() - summaryStart)).raw(magic().b);
  EXPECT_EQ(summaryStart, 282U);
  EXPECT_EQ(summaryOffsetStart, 537U);
  ASSERT_EQ(e.b.size(), 678U);
  ASSERT_EQ(actual.size(), e.b.size());
  const auto diff = std::mismatch(actual.begin(), actual.end(), e.b.begin());
  EXPECT_TRUE(diff.first == actual.end()) << "first difference at byte " << (diff.first - actual.begin());
  // Literal spot checks: magic, Header (op 0x01, length 22, "ros2", "explorb-gs"), Chunk opcode.
  const Bytes head{0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n', 0x01, 22,  0,   0,   0, 0,
                   0,    0,   0,   4,   0,   0,   0,    'r',  'o',  's', '2', 10,  0, 0,
                   0,    'e', 'x', 'p', 'l', 'o', 'r',  'b',  '-',  'g', 's', 0x06};
  EXPECT_TRUE(std::equal(head.begin(), head.end(), actual.begin()));
  EXPECT_EQ(actual.at(269), 0x0F);
  EXPECT_EQ(actual.at(641), 0x02);
}

TEST_F(McapTest, EveryTruncationIsReportedAsTruncated) {
  const Bytes b = writeTiny(file("t.mcap"));
  const auto cut = [&](size_t n) { return openError(Bytes(b.begin(), b.begin() + long(n))); };
  for (size_t n = 0; n < b.size(); ++n) EXPECT_TRUE(Contains(cut(n), "truncated")) << n;
  EXPECT_TRUE(Contains(cut(5), "shorter than the 8-byte magic"));
  EXPECT_TRUE(Contains(cut(8), "ends at byte offset 8 without a Footer"));
  EXPECT_TRUE(Contains(cut(12), "truncated record at byte offset 8"));
  EXPECT_TRUE(Contains(cut(100), "truncated record at byte offset 39 (Chunk"));
  EXPECT_TRUE(Contains(cut(b.size() - 3), "closing magic"));
}

TEST_F(McapTest, CorruptionGivesTheSpecificError) {
  Bytes b = writeTiny(file("c.mcap"));
  Bytes flipped = b;
  flipped[39 + 49 + 107 + 9 + 22 + 8] ^= 0x20;  // the 'h' of the message payload in the chunk
  EXPECT_TRUE(Contains(openError(flipped), "CRC mismatch in Chunk at byte offset 39"));
  flipped = b;
  flipped[300] ^= 0x01;  // summary Schema record
  EXPECT_TRUE(Contains(openError(flipped), "summary CRC mismatch"));
  flipped = b;
  flipped[250] ^= 0x01;  // MessageIndex: covered by the data section CRC
  EXPECT_TRUE(Contains(openError(flipped), "data section CRC mismatch"));
  flipped = b;
  flipped[0] = 0x88;
  EXPECT_TRUE(Contains(openError(flipped), "bad magic at byte offset 0"));
  flipped = b;
  flipped[5] = '1';
  EXPECT_TRUE(Contains(openError(flipped), "unsupported MCAP major version"));
  flipped = b;
  flipped.back() ^= 0x01;
  EXPECT_TRUE(Contains(openError(flipped), "bad magic at byte offset 670"));
  EXPECT_TRUE(Contains(openError(Bytes{'n', 'o', 't', ' ', 'm', 'c', 'a', 'p', '!'}), "bad magic"));
  McapReader r;
  EXPECT_TRUE(Contains(r.open(file("missing.mcap")), "cannot open"));
  for (size_t i = 0; i < b.size(); ++i) {  // no single-bit flip anywhere goes unnoticed
    for (const uint8_t bit : {uint8_t{0x01}, uint8_t{0x80}}) {
      flipped = b;
      flipped[i] ^= bit;
      EXPECT_FALSE(openError(flipped).empty()) << "byte " << i << " bit " << int{bit};
    }
  }
}

TEST_F(McapTest, ReadsHandMadeUnchunkedFilesAndRejectsCompression) {
  const Bytes one{1, 2, 3};
  Builder f = magic().raw(header("", "hand").b);
  f.raw(schemaRec(1, "a/msg/B", "ros2msg", "int8 x\n").b);
  f.raw(channelRec(1, 1, "/b", "cdr", "k", "v").b).raw(messageRec(1, 5, 300, 30, one).b);
  f.raw(channelRec(2, 0, "/c", "json", "k", "v").b).raw(messageRec(2, 6, 100, 10, {}).b);
  f.raw(messageRec(1, 7, 200, 20, one).b);
  Builder good = f;
  good.raw(dataEnd(mcap::crc32(f.b.data(), f.b.size())).b).raw(footer(0, 0, 0).b).raw(magic().b);
  writeFile(file("hand.mcap"), good.b);
  McapReader r;
  ASSERT_EQ(r.open(file("hand.mcap")), "");
  EXPECT_EQ(r.library(), "hand");
  EXPECT_FALSE(r.hasStatistics());
  McapReader::Message m;
  std::vector<uint32_t> sequences;
  while (r.next(m)) sequences.push_back(m.sequence);
  EXPECT_EQ(sequences, (std::vector<uint32_t>{6, 7, 5}));
  EXPECT_EQ(m.data, one);
  EXPECT_EQ(m.publishTimeNs, 30U);
  EXPECT_EQ(openError(magic().raw(header("", "").b).raw(footer(0, 0, 0).b).raw(magic().b).b), "");

  Builder badCrc = f;  // a wrong data section CRC
  badCrc.raw(dataEnd(0x12345678).b).raw(footer(0, 0, 0).b).raw(magic().b);
  EXPECT_TRUE(Contains(openError(badCrc.b), "data section CRC mismatch"));
  Builder orphan = magic().raw(header("", "").b).raw(messageRec(3, 1, 1, 1, one).b);
  orphan.raw(footer(0, 0, 0).b).raw(magic().b);
  EXPECT_TRUE(Contains(openError(orphan.b), "refers to channel id 3"));
  Builder zstd = magic().raw(header("ros2", "x").b);
  zstd.raw(chunkRec(1, 2, Bytes(10, 0xAB), "zstd", 100, 0).b).raw(dataEnd(0).b);
  zstd.raw(footer(0, 0, 0).b).raw(magic().b);
  EXPECT_TRUE(Contains(openError(zstd.b), "chunk compression 'zstd' is not supported"));
}

// sim_bridge/ground/recording/testdata/reference-mcap-ts.mcap was written by the reference TypeScript
// library (@mcap/core 2.2.2, which Foxglove Studio uses): one uncompressed chunk, channel ids from
// 0, non-zero data section and summary CRCs.
TEST_F(McapTest, ReadsAFileOfTheReferenceLibrary) {
  const Bytes b = readFile(EXPLORB_SOURCE_DIR "/sim_bridge/ground/recording/testdata/reference-mcap-ts.mcap");
  ASSERT_EQ(b.size(), 849U);
  writeFile(file("ref.mcap"), b);
  McapReader r;
  ASSERT_EQ(r.open(file("ref.mcap")), "");
  EXPECT_EQ(r.library(), "ts");
  ASSERT_EQ(r.channels().size(), 2U);
  EXPECT_EQ(r.channels().at(0).topic, "/a");
  EXPECT_EQ(r.channels().at(0).metadata.at("k"), "v");
  EXPECT_EQ(r.channels().at(1).messageEncoding, "json");
  EXPECT_EQ(r.schemas().at(1).data, kStringMsg);
  EXPECT_EQ(r.chunkIndexes().size(), 1U);
  EXPECT_EQ(r.statistics().messageCount, 3U);
  McapReader::Message m;
  std::vector<uint64_t> times;
  while (r.next(m)) times.push_back(m.logTimeNs);
  EXPECT_EQ(times, (std::vector<uint64_t>{10, 20, 30}));
  EXPECT_EQ(m.sequence, 1U);
  EXPECT_EQ(m.publishTimeNs, 29U);
  EXPECT_EQ(m.data, (Bytes{0, 1, 0, 0, 2, 0, 0, 0, 'h', 0}));
  for (size_t i = 0; i < b.size(); ++i) {  // its CRCs are checked too
    Bytes flipped = b;
    flipped[i] ^= 0x04;
    EXPECT_FALSE(openError(flipped).empty()) << "byte " << i;
  }
}

}  // namespace
}  // namespace explorb::gs
