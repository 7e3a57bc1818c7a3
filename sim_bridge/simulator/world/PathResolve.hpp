#pragma once
// Internal to explorb_sim_world: file names as the AWS worlds write them (model:// and file://
// URIs, relative paths, names whose case differs from the files on disk).
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace explorb::sim::detail {

std::string toLower(std::string_view s);
std::string trim(std::string_view s);

// The existing file at `path`; where a component does not exist exactly, the one entry of that
// folder whose name matches case-insensitively (the smallest such name if several do).
std::optional<std::filesystem::path> findCaseInsensitive(const std::filesystem::path& path);

// Where a URI points: "model://NAME/rest" -> modelsDir/NAME/rest, "file:///abs" -> /abs,
// "file://rel" -> packageRoot/rel (the bookstore's "file://models/..."), anything else is a path
// relative to baseDir (percent escapes decoded).
std::filesystem::path uriToPath(std::string_view uri, const std::filesystem::path& packageRoot,
                                const std::filesystem::path& modelsDir, const std::filesystem::path& baseDir);

// `path` relative to `base` when it lies inside it, else `path` itself (for messages).
std::string displayPath(const std::filesystem::path& path, const std::filesystem::path& base);

// FNV-1a, for seeds derived from names.
std::uint32_t hashName(std::string_view s);

}  // namespace explorb::sim::detail
