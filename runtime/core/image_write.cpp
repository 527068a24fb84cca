#include "runtime/core/image_write.hpp"

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <vector>

namespace imp::files {

Status writeImage(const std::string& path, const cv::Mat& image, Sync sync) {
  std::vector<unsigned char> bytes;
  try {
    const std::string extension = std::filesystem::path(path).extension().string();
    if (!cv::imencode(extension.empty() ? ".png" : extension, image, bytes))
      return fail(ErrorCode::Io, path + ": cannot encode the image");
  } catch (const cv::Exception& e) {
    return fail(ErrorCode::Io, path + ": " + e.msg);
  }
  return writeAtomically(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()), sync);
}

}  // namespace imp::files
