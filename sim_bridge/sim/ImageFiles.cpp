#include "sim_bridge/sim/ImageFiles.hpp"

#include <opencv2/imgcodecs.hpp>

namespace explorb::sim {

bool writePngAtomically(const std::filesystem::path& path, const cv::Mat& image) {
  const std::string part = path.string() + ".part.png";
  if (!cv::imwrite(part, image)) return false;
  std::error_code ec;
  std::filesystem::rename(part, path, ec);
  return !ec;
}

}  // namespace explorb::sim
