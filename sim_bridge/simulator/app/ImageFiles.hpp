#pragma once
// Image files that are either complete or absent: written under a temporary name, then renamed.
#include <opencv2/core.hpp>

#include <filesystem>

namespace explorb::sim {

bool writePngAtomically(const std::filesystem::path& path, const cv::Mat& image);

}  // namespace explorb::sim
