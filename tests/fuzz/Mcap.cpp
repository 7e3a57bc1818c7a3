// Fuzzes the MCAP reader (sim_bridge/ground/recording/McapReader): open() on any file returns ""
// or an error, and after a successful open every message it indexed can be read back with next().
// Seeds: the committed reference file (testdata/reference-mcap-ts.mcap) and files McapWriter
// writes, chunked and not (SeedWriter.cpp).
#include <cstddef>
#include <cstdint>
#include <string>

#include "sim_bridge/ground/recording/McapReader.hpp"
#include "tests/fuzz/FuzzSupport.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = (explorb::fuzz::Scratch::dir() / "fuzz.mcap").string();
  explorb::fuzz::writeFile(path, explorb::fuzz::bytesOf(data, size));
  explorb::gs::McapReader reader;
  const std::string error = reader.open(path);
  if (!error.empty()) {
    if (reader.isOpen() || error.rfind(path, 0) != 0) __builtin_trap();
    return 0;
  }
  explorb::gs::McapReader::Message m;
  std::size_t read = 0;
  while (reader.next(m)) {
    if (reader.channels().count(m.channelId) == 0) __builtin_trap();  // a message of no channel
    ++read;
  }
  if (read != reader.messageCount() && reader.error().empty()) __builtin_trap();
  return 0;
}
