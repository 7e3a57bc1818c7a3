#pragma once
// Files that are complete or absent (SPEC section 7: a reader of a run folder never sees half a
// file, also after a crash or a power cut): the content goes to a temporary file beside the target
// (NAME.part, or NAME.part.EXT for writers that choose a format by the extension, like cv::imwrite),
// which is flushed to the disk (fsync), renamed over the target, and the directory flushed too (the
// rename itself is then durable). The one implementation of that idea in the project.
// Start-up, shut-down and checkpoints only: these block on the disk.
#include <filesystem>
#include <string>
#include <string_view>

namespace explorb::formats {

// The temporary name `path` is written under. keepExtension: NAME.part.EXT (the writer picks the
// format by the extension), else NAME.part.
[[nodiscard]] std::filesystem::path partPathOf(const std::filesystem::path& path, bool keepExtension = false);

// A complete temporary file `part` becomes `path`: fsync of it, rename, fsync of the directory.
// "" on success, else an error naming the file; `part` is removed on failure.
[[nodiscard]] std::string commitPart(const std::filesystem::path& part, const std::filesystem::path& path);

// Writes `content` to partPathOf(path) and commits it. "" or the error naming the file.
[[nodiscard]] std::string writeFileAtomically(const std::filesystem::path& path, std::string_view content);

}  // namespace explorb::formats
