#include "drivers/formats/AtomicFile.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace explorb::formats {
namespace fs = std::filesystem;
namespace {

std::string errnoText() { return std::strerror(errno); }

// fsync of an open descriptor's file (or directory); false with errno set on failure.
bool syncPath(const fs::path& p, int flags) {
  const int fd = ::open(p.c_str(), flags | O_CLOEXEC);
  if (fd < 0) return false;
  const bool ok = ::fsync(fd) == 0;
  const int saved = errno;
  ::close(fd);
  errno = saved;
  return ok;
}

}  // namespace

fs::path partPathOf(const fs::path& path, bool keepExtension) {
  if (keepExtension && path.has_extension()) {
    fs::path p = path;
    return p.replace_extension(".part" + path.extension().string());
  }
  return fs::path(path.string() + ".part");
}

std::string commitPart(const fs::path& part, const fs::path& path) {
  std::error_code ignored;
  if (!syncPath(part, O_RDONLY)) {
    const std::string e = "cannot flush " + part.string() + " to the disk: " + errnoText();
    fs::remove(part, ignored);
    return e;
  }
  std::error_code ec;
  fs::rename(part, path, ec);
  if (ec) {
    fs::remove(part, ignored);
    return "cannot move " + part.string() + " to " + path.string() + ": " + ec.message();
  }
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  if (!syncPath(dir, O_RDONLY | O_DIRECTORY)) return "cannot flush the folder " + dir.string() + ": " + errnoText();
  return {};
}

std::string writeFileAtomically(const fs::path& path, std::string_view content) {
  const fs::path part = partPathOf(path);
  const int fd = ::open(part.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return "cannot create " + part.string() + ": " + errnoText();
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const std::string e = "cannot write " + part.string() + ": " + errnoText();
      ::close(fd);
      std::error_code ignored;
      fs::remove(part, ignored);
      return e;
    }
    done += static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0) {
    const std::string e = "cannot write " + part.string() + ": " + errnoText();
    std::error_code ignored;
    fs::remove(part, ignored);
    return e;
  }
  return commitPart(part, path);
}

}  // namespace explorb::formats
