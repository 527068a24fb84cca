#pragma once
// An image written as the file its name's extension says (.png, .jpg), and put in place as
// every file the station writes is (file_write.hpp): a new file of our own renamed over
// the name, never written through a link planted there, never half a file.
#include <string>

#include <opencv2/core.hpp>

#include "runtime/core/file_write.hpp"

namespace imp::files {

Status writeImage(const std::string& path, const cv::Mat& image, Sync sync = Sync::Yes);

}  // namespace imp::files
