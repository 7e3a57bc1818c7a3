#include "sim_bridge/simulator/world/PathResolve.hpp"

#include <algorithm>
#include <cctype>
#include <system_error>

namespace explorb::sim::detail {

namespace fs = std::filesystem;

std::string toLower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

std::string trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t\r\n");
  return std::string(s.substr(first, last - first + 1));
}

std::optional<fs::path> findCaseInsensitive(const fs::path& path) {
  std::error_code ec;
  const fs::path normal = path.lexically_normal();
  if (fs::exists(normal, ec)) return normal;
  fs::path current = normal.has_root_path() ? normal.root_path() : fs::path(".");
  for (const fs::path& part : normal.relative_path()) {
    const fs::path exact = current / part;
    if (part == "." || part == ".." || fs::exists(exact, ec)) {
      current = exact;
      continue;
    }
    const std::string wanted = toLower(part.string());
    std::optional<fs::path> best;
    for (fs::directory_iterator it(current, ec), end; !ec && it != end; it.increment(ec)) {
      const fs::path name = it->path().filename();
      if (toLower(name.string()) == wanted && (!best || name < *best)) best = name;
    }
    if (!best) return std::nullopt;
    current /= *best;
  }
  return current.lexically_normal();
}

namespace {

std::string percentDecode(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '%' && i + 2 < s.size() && std::isxdigit(static_cast<unsigned char>(s[i + 1])) &&
        std::isxdigit(static_cast<unsigned char>(s[i + 2]))) {
      out.push_back(static_cast<char>(std::stoi(std::string(s.substr(i + 1, 2)), nullptr, 16)));
      i += 2;
    } else {
      out.push_back(s[i]);
    }
  }
  return out;
}

}  // namespace

fs::path uriToPath(std::string_view uri, const fs::path& packageRoot, const fs::path& modelsDir,
                   const fs::path& baseDir) {
  const std::string text = percentDecode(trim(uri));
  constexpr std::string_view kModel = "model://";
  constexpr std::string_view kFile = "file://";
  if (text.starts_with(kModel)) return (modelsDir / text.substr(kModel.size())).lexically_normal();
  if (text.starts_with(kFile)) {
    const fs::path rest(text.substr(kFile.size()));
    return (rest.is_absolute() ? rest : packageRoot / rest).lexically_normal();
  }
  const fs::path p(text);
  return (p.is_absolute() ? p : baseDir / p).lexically_normal();
}

std::string displayPath(const fs::path& path, const fs::path& base) {
  const fs::path rel = path.lexically_normal().lexically_relative(base.lexically_normal());
  if (rel.empty() || *rel.begin() == "..") return path.lexically_normal().string();
  return rel.string();
}

std::uint32_t hashName(std::string_view s) {
  std::uint32_t h = 2166136261U;
  for (const char c : s) {
    h ^= static_cast<unsigned char>(c);
    h *= 16777619U;
  }
  return h;
}

}  // namespace explorb::sim::detail
