#include "runtime/core/calibration_io.hpp"

#include <opencv2/core.hpp>
#include <opencv2/core/eigen.hpp>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <sstream>

#include "runtime/core/config_files.hpp"
#include "runtime/core/file_write.hpp"

namespace imp::calibration {
namespace {

// OpenCV sizes a matrix by its `rows` and `cols` before it reads `data`, and its channels by
// `dt`: checked here first, or a typo asks for gigabytes (found by fuzzing: a mangled `cols`).
Status checkMatrixNode(const cv::FileNode& node, int total) {
  if (!node.isMap()) return fail(ErrorCode::InvalidArgument, "not an OpenCV matrix (rows, cols, dt, data)");
  const cv::FileNode rows = node["rows"], cols = node["cols"], dt = node["dt"], data = node["data"];
  if (!rows.isInt() || !cols.isInt() || !dt.isString() || !data.isSeq())
    return fail(ErrorCode::InvalidArgument, "not an OpenCV matrix (rows, cols, dt, data)");
  const long long r = static_cast<int>(rows), c = static_cast<int>(cols);
  if (r * c != total || static_cast<long long>(data.size()) != total || static_cast<std::string>(dt).size() != 1)
    return fail(ErrorCode::InvalidArgument, "expected " + std::to_string(total) + " values of one type, got rows " +
                                                std::to_string(r) + ", cols " + std::to_string(c) + ", " +
                                                std::to_string(data.size()) + " values of dt '" +
                                                static_cast<std::string>(dt) + "'");
  return {};
}

// Reads a rows x cols matrix from `key`, with an error naming file and key.
template <int Rows, int Cols>
Result<Eigen::Matrix<double, Rows, Cols>> readMatrix(const cv::FileStorage& fs,
                                                     const std::string& path,
                                                     const std::string& key) {
  const cv::FileNode node = fs[key];
  if (node.empty()) return fail(ErrorCode::NotFound, path + ": missing key '" + key + "'");
  if (auto s = checkMatrixNode(node, Rows * Cols); !s) return fail(ErrorCode::InvalidArgument, path + ": " + key + ": " + s.error().message);
  cv::Mat m;
  try {
    node >> m;
  } catch (const cv::Exception& e) {
    return fail(ErrorCode::InvalidArgument, path + ": " + key + ": not an OpenCV matrix");
  }
  if (m.total() != static_cast<std::size_t>(Rows * Cols) || m.channels() != 1)
    return fail(ErrorCode::InvalidArgument, path + ": " + key + ": expected " +
                                                std::to_string(Rows) + "x" + std::to_string(Cols) +
                                                " values, got " + std::to_string(m.rows) + "x" +
                                                std::to_string(m.cols));
  m = m.reshape(1, Rows);
  m.convertTo(m, CV_64F);
  Eigen::Matrix<double, Rows, Cols> out;
  cv::cv2eigen(m, out);
  if (!out.allFinite())
    return fail(ErrorCode::InvalidArgument, path + ": " + key + ": contains a non-finite value");
  return out;
}

constexpr int kMaxImageSide = 16384;

Result<int> readPositiveInt(const cv::FileStorage& fs, const std::string& path,
                            const std::string& key) {
  const cv::FileNode node = fs[key];
  if (node.empty()) return fail(ErrorCode::NotFound, path + ": missing key '" + key + "'");
  // Cameras are a few thousand pixels wide: a size beyond 16384 is a typo that would
  // otherwise ask OpenCV for gigabytes.
  if (!node.isInt() || static_cast<int>(node) <= 0 || static_cast<int>(node) > kMaxImageSide)
    return fail(ErrorCode::InvalidArgument,
                path + ": " + key + ": expected an integer within [1, " + std::to_string(kMaxImageSide) + "]");
  return static_cast<int>(node);
}

Result<CameraIntrinsics> readEye(const cv::FileStorage& fs, const std::string& path,
                                 const std::string& suffix, int width, int height) {
  CameraIntrinsics eye;
  eye.width = width;
  eye.height = height;
  auto K = readMatrix<3, 3>(fs, path, "camera_matrix" + suffix);
  if (!K) return std::unexpected(K.error());
  if ((*K)(0, 0) <= 0 || (*K)(1, 1) <= 0 || (*K)(2, 2) != 1.0)
    return fail(ErrorCode::InvalidArgument,
                path + ": camera_matrix" + suffix + ": needs fx, fy > 0 and K(2,2) = 1");
  eye.K = *K;
  auto D = readMatrix<5, 1>(fs, path, "distortion_coefficients" + suffix);
  if (!D) return std::unexpected(D.error());
  eye.distortion = *D;
  return eye;
}

}  // namespace

namespace {

// OpenCV 4.6's YAML parser never returns on some malformed indentation (found by fuzzing:
// a document whose first key is indented, a shallower key with no value, then a list item
// at column 0). OpenCV writes a calibration's keys at column 0; a text whose first key is
// not there never reaches its parser.
Status checkFirstKey(const std::string& path, const std::string& text) {
  std::size_t at = 0;
  for (int line = 1; at < text.size(); ++line) {
    const std::size_t end = std::min(text.find('\n', at), text.size());
    const std::string_view l(text.data() + at, end - at);
    at = end + 1;
    const std::size_t first = l.find_first_not_of(" \t\r");
    if (first == std::string_view::npos || l[first] == '#' || l.rfind("%YAML", 0) == 0 || l.rfind("---", 0) == 0) continue;
    if (first == 0) return {};
    return fail(ErrorCode::InvalidArgument, path + ":" + std::to_string(line) +
                                                ": not OpenCV FileStorage YAML: its first key is indented (keys start at column 0)");
  }
  return {};
}

// Counts documents and nothing else.
struct DocumentCounter : YAML::EventHandler {
  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

// Documents in `body`, counted up to two: yaml-cpp 0.7's LoadAll never returns on some
// texts (found by fuzzing: ",L:M!"), its parser handing out documents without end.
int documentsUpToTwo(const std::string& body) {
  std::istringstream in(body);
  YAML::Parser parser(in);
  DocumentCounter counter;
  int n = 0;
  while (n < 2 && parser.HandleNextDocument(counter)) ++n;
  return n;
}

// More texts hang it (found by fuzzing: documents after documents, with list items and
// indented keys between them), so a text reaches it only when yaml-cpp reads it as what
// OpenCV writes: one document, a map with its keys at column 0.
Status checkShape(const std::string& path, const std::string& text) {
  std::string body = text;
  if (body.rfind("%YAML:", 0) == 0) body.erase(0, std::min(body.find('\n'), body.size()));  // OpenCV's own header
  YAML::Node document;
  int documents = 0;
  try {
    documents = documentsUpToTwo(body);
    if (documents == 1) document = YAML::Load(body);
  } catch (const YAML::Exception& e) {
    return fail(ErrorCode::InvalidArgument,
                path + ":" + std::to_string(e.mark.line + 1) + ": not OpenCV FileStorage YAML: " + e.msg);
  }
  if (documents != 1)
    return fail(ErrorCode::InvalidArgument, path + ": not OpenCV FileStorage YAML: " +
                                                (documents == 0 ? "no YAML document" : "several YAML documents") +
                                                ", expected one");
  if (!document.IsMap())
    return fail(ErrorCode::InvalidArgument, path + ": expected a map of keys (image_width, camera_matrix_left, ...)");
  for (const auto& entry : document)
    if (entry.first.Mark().column != 0)
      return fail(ErrorCode::InvalidArgument, path + ":" + std::to_string(entry.first.Mark().line + 1) +
                                                  ": not OpenCV FileStorage YAML: a key not at column 0");
  return {};
}

Result<cv::FileStorage> openStorage(const std::string& path) {
  auto text = config::readTextFile(path);
  if (!text) return std::unexpected(text.error());
  if (auto s = checkFirstKey(path, *text); !s) return std::unexpected(s.error());
  if (auto s = checkShape(path, *text); !s) return std::unexpected(s.error());
  cv::FileStorage fs;
  try {
    fs.open(*text, cv::FileStorage::READ | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML);
  } catch (const cv::Exception& e) {
    return fail(ErrorCode::InvalidArgument, path + ": not OpenCV FileStorage YAML: " + e.msg);
  } catch (const std::exception& e) {  // its parser lets std::length_error out too (found by fuzzing)
    return fail(ErrorCode::InvalidArgument, path + ": not OpenCV FileStorage YAML: " + e.what());
  }
  if (!fs.isOpened()) return fail(ErrorCode::InvalidArgument, path + ": not OpenCV FileStorage YAML");
  // Looking a key up in anything but a map throws (found by fuzzing: a top-level list).
  if (!fs.root().isMap())
    return fail(ErrorCode::InvalidArgument, path + ": expected a map of keys (image_width, camera_matrix_left, ...)");
  return fs;
}

// OpenCV reports a malformed node by throwing; the reads below check what they can first, and
// this turns whatever else throws into an error naming the file rather than a crash.
template <class Read>
Result<StereoCalibration> guarded(const std::string& path, Read read) {
  try {
    return read();
  } catch (const cv::Exception& e) {
    return fail(ErrorCode::InvalidArgument, path + ": not a calibration file OpenCV can read: " + e.msg);
  } catch (const std::exception& e) {
    return fail(ErrorCode::InvalidArgument, path + ": not a calibration file OpenCV can read: " + e.what());
  }
}

Result<StereoCalibration> readMono(const cv::FileStorage& fs, const std::string& path) {
  auto width = readPositiveInt(fs, path, "image_width");
  if (!width) return std::unexpected(width.error());
  auto height = readPositiveInt(fs, path, "image_height");
  if (!height) return std::unexpected(height.error());
  auto eye = readEye(fs, path, "", *width, *height);
  if (!eye) return std::unexpected(eye.error());
  StereoCalibration calib;
  calib.left = calib.right = *eye;
  return calib;
}

}  // namespace

namespace {

// The baseline of an HMD's two cameras: they sit about an eye distance apart (54-74 mm for
// adults; the sim rig's 64 mm), so (10, 500] mm takes any head-mounted pair with room on
// both sides. A zero baseline makes every stereo solve singular (each frame lost); one in
// millimetres typed where metres belong (-64 for -0.064, issue 30) is 1000 times too wide, so
// stereo tracking failed silently and `calibrate export-ros` wrote Tx = -35839.
constexpr double kMinBaselineM = 0.01, kMaxBaselineM = 0.5;

Status checkBaseline(const Eigen::Vector3d& T, const std::string& path) {
  const double b = T.norm();
  if (b > kMinBaselineM && b <= kMaxBaselineM) return {};
  char text[200];
  std::snprintf(text, sizeof text,
                ": T: the baseline between the cameras is %g mm; expected |T| in (%g, %g] m for an HMD's "
                "cameras (T is in metres: 0.064 for 64 mm)",
                b * 1e3, kMinBaselineM, kMaxBaselineM);
  return fail(ErrorCode::InvalidArgument, path + text);
}

Result<StereoCalibration> readStereoFrom(const cv::FileStorage& fs, const std::string& path) {
  auto width = readPositiveInt(fs, path, "image_width");
  if (!width) return std::unexpected(width.error());
  auto height = readPositiveInt(fs, path, "image_height");
  if (!height) return std::unexpected(height.error());
  StereoCalibration calib;
  auto left = readEye(fs, path, "_left", *width, *height);
  if (!left) return std::unexpected(left.error());
  auto right = readEye(fs, path, "_right", *width, *height);
  if (!right) return std::unexpected(right.error());
  calib.left = *left;
  calib.right = *right;
  auto R = readMatrix<3, 3>(fs, path, "R");
  if (!R) return std::unexpected(R.error());
  if (((*R) * R->transpose() - Eigen::Matrix3d::Identity()).norm() > 1e-6 || R->determinant() < 0)
    return fail(ErrorCode::InvalidArgument, path + ": R: not a rotation matrix");
  auto T = readMatrix<3, 1>(fs, path, "T");
  if (!T) return std::unexpected(T.error());
  if (auto s = checkBaseline(*T, path); !s) return std::unexpected(s.error());
  calib.R = *R;
  calib.T = *T;
  return calib;
}

}  // namespace

Result<StereoCalibration> readStereoOrMono(const std::string& path, bool* isStereo) {
  auto fs = openStorage(path);
  if (!fs) return std::unexpected(fs.error());
  return guarded(path, [&] {
    const bool stereo = !(*fs)["camera_matrix_left"].empty() || (*fs)["camera_matrix"].empty();
    if (isStereo != nullptr) *isStereo = stereo;
    return stereo ? readStereoFrom(*fs, path) : readMono(*fs, path);
  });
}

Result<StereoCalibration> readStereo(const std::string& path) {
  auto fs = openStorage(path);
  if (!fs) return std::unexpected(fs.error());
  return guarded(path, [&] { return readStereoFrom(*fs, path); });
}

Status writeStereo(const std::string& path, const StereoCalibration& calib,
                   double avgReprojectionErrorPx) {
  cv::FileStorage fs;
  std::string text;
  try {  // written in memory, then put in place as every file is (file_write.hpp)
    if (!fs.open(path, cv::FileStorage::WRITE | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML))
      return fail(ErrorCode::Io, path + ": cannot open for writing");
    auto put = [&fs](const std::string& key, const auto& eigenMatrix) {
      cv::Mat m;
      cv::eigen2cv(eigenMatrix, m);
      fs << key << m;
    };
    fs << "image_width" << calib.left.width << "image_height" << calib.left.height;
    put("camera_matrix_left", calib.left.K);
    put("distortion_coefficients_left", calib.left.distortion);
    put("camera_matrix_right", calib.right.K);
    put("distortion_coefficients_right", calib.right.distortion);
    put("R", calib.R);
    put("T", calib.T);
    if (avgReprojectionErrorPx >= 0) fs << "avg_reprojection_error" << avgReprojectionErrorPx;
    text = fs.releaseAndGetString();
  } catch (const cv::Exception& e) {
    return fail(ErrorCode::Io, path + ": " + e.msg);
  }
  return files::writeAtomically(path, text);
}

}  // namespace imp::calibration
