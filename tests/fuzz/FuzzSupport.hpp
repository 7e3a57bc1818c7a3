#pragma once
// What the libFuzzer harnesses of tests/fuzz share: a scratch folder of their own (for the parsers
// that only read paths), writing an input there as a file, and cutting one input into the several
// files a folder format needs. Nothing here knows any parser.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace explorb::fuzz {

// explorb-fuzz-PID under $TMPDIR, else under /dev/shm (a tmpfs: rewriting a file thousands of
// times a second on ext4 waits for writeback at each truncation), else under /tmp. Made on first
// use and removed when the process exits normally (a crashing run leaves it to look at).
class Scratch {
 public:
  static const std::filesystem::path& dir() {
    static const Scratch s;
    return s.dir_;
  }
  Scratch(const Scratch&) = delete;
  Scratch& operator=(const Scratch&) = delete;

 private:
  Scratch() : dir_(base() / ("explorb-fuzz-" + std::to_string(::getpid()))) {
    std::filesystem::create_directories(dir_);
  }
  static std::filesystem::path base() {
    std::error_code ec;
    if (std::getenv("TMPDIR") == nullptr && std::filesystem::is_directory("/dev/shm", ec) &&
        ::access("/dev/shm", W_OK) == 0) {
      return "/dev/shm";
    }
    return std::filesystem::temp_directory_path();
  }
  ~Scratch() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  std::filesystem::path dir_;
};

// Writes bytes to `path` (its folders made), replacing what was there; aborts if it cannot, since a
// harness that silently fed nothing would report coverage it did not get.
inline void writeFile(const std::filesystem::path& path, std::string_view bytes) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) std::abort();
}

inline std::string_view bytesOf(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// The parts of `input` between lines that are exactly `marker` (e.g. "=== next file"): part 0 is
// what comes before the first marker line. At most `maxParts` parts; the last one takes the rest.
inline std::vector<std::string_view> splitParts(std::string_view input, std::string_view marker, std::size_t maxParts) {
  std::vector<std::string_view> parts;
  const std::string separator = "\n" + std::string(marker) + "\n";
  while (parts.size() + 1 < maxParts) {
    const std::size_t at = input.find(separator);
    if (at == std::string_view::npos) break;
    parts.push_back(input.substr(0, at + 1));  // keeps the part's last newline
    input.remove_prefix(at + separator.size());
  }
  parts.push_back(input);
  return parts;
}

}  // namespace explorb::fuzz
