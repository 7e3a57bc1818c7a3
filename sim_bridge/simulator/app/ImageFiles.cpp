#include "sim_bridge/simulator/app/ImageFiles.hpp"

#include <opencv2/imgcodecs.hpp>

#include "drivers/formats/AtomicFile.hpp"

namespace explorb::sim {

bool writePngAtomically(const std::filesystem::path& path, const cv::Mat& image) {
  const std::filesystem::path part = formats::partPathOf(path, true);
  return cv::imwrite(part.string(), image) && formats::commitPart(part, path).empty();
}

}  // namespace explorb::sim
