#include "runtime/ibr/scene_dataset.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "runtime/core/calibration_io.hpp"
#include "runtime/core/csv_file.hpp"
#include "runtime/core/file_write.hpp"
#include "runtime/core/image_mat.hpp"
#include "runtime/core/out_path.hpp"
#include "runtime/core/yaml_loader.hpp"

namespace imp::ibr {
namespace {

namespace fs = std::filesystem;
constexpr const char* kFormat = "imp-scene-capture";
constexpr int kVersion = 1;
constexpr const char* kPosesHeader = "index,file,eye,timestamp_ns,tracking,rms_px,tx,ty,tz,qw,qx,qy,qz";

bool number(const std::string& text, double& out) { return parseCsvField(text, out) && std::isfinite(out); }

// One poses.csv row; `where` is "DIR/poses.csv:LINE".
Result<CapturedView> parsePose(const std::vector<std::string>& f, const std::string& where, long long expectedIndex) {
  if (f.size() != 13) return fail(ErrorCode::InvalidArgument, where + ": expected 13 fields (" + kPosesHeader + "), got " +
                                                                  std::to_string(f.size()));
  long long index = 0, timestamp = 0;
  double v[8];
  bool ok = parseCsvField(f[0], index) && parseCsvField(f[3], timestamp) && number(f[5], v[0]);
  for (int i = 0; i < 7 && ok; ++i) ok = number(f[6 + i], v[1 + i]);
  if (!ok) return fail(ErrorCode::InvalidArgument, where + ": index, timestamp_ns, rms_px and the pose must be numbers");
  if (index != expectedIndex)
    return fail(ErrorCode::InvalidArgument, where + ": index " + std::to_string(index) + ", expected " +
                                                std::to_string(expectedIndex) + " (rows in order from 0)");
  if (f[2] != "left" && f[2] != "right") return fail(ErrorCode::InvalidArgument, where + ": eye must be left or right");
  if (f[1].empty() || f[1].find("..") != std::string::npos || f[1].front() == '/')
    return fail(ErrorCode::InvalidArgument, where + ": file must be a path inside the dataset");
  const Eigen::Quaterniond q(v[4], v[5], v[6], v[7]);
  if (std::abs(q.norm() - 1.0) > 1e-3)
    return fail(ErrorCode::InvalidArgument, where + ": the rotation (qw,qx,qy,qz) is not a unit quaternion (norm " +
                                                std::to_string(q.norm()) + ")");
  CapturedView view;
  view.file = f[1];
  view.eye = f[2] == "left" ? 0 : 1;
  view.timestamp = timestamp;
  view.tracking = f[4];
  view.rmsPx = v[0];
  view.T_cam_board.linear() = q.normalized().toRotationMatrix();
  view.T_cam_board.translation() = Eigen::Vector3d(v[1], v[2], v[3]);
  return view;
}

Result<std::vector<CapturedView>> readPoses(const std::string& path) {
  auto rows = readCsvFile(path, kPosesHeader, "missing (the poses of the captured images)");
  if (!rows) return std::unexpected(rows.error());
  std::vector<CapturedView> views;
  for (const CsvRow& row : *rows) {
    auto view = parsePose(row.fields, path + ":" + std::to_string(row.line), static_cast<long long>(views.size()));
    if (!view) return std::unexpected(view.error());
    views.push_back(std::move(*view));
  }
  return views;
}

// The PNG signature and the IHDR size: cheap enough to check every image at load.
Status checkPng(const std::string& path, const cv::Size& expected, const std::string& listedAt) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail(ErrorCode::NotFound, path + ": missing (listed in " + listedAt + ")");
  unsigned char h[24] = {};
  in.read(reinterpret_cast<char*>(h), sizeof h);
  static const unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (in.gcount() < 24 || !std::equal(kSignature, kSignature + 8, h) || std::string(h + 12, h + 16) != "IHDR")
    return fail(ErrorCode::InvalidArgument, path + ": not a PNG image (corrupt or truncated)");
  auto be32 = [&](int o) { return (h[o] << 24) | (h[o + 1] << 16) | (h[o + 2] << 8) | h[o + 3]; };
  if (be32(16) != expected.width || be32(20) != expected.height)
    return fail(ErrorCode::InvalidArgument, path + ": " + std::to_string(be32(16)) + "x" + std::to_string(be32(20)) +
                                                ", the calibration's images are " + std::to_string(expected.width) +
                                                "x" + std::to_string(expected.height));
  return {};
}

// The manifest's file entry `key`, resolved in the dataset folder.
Result<std::string> manifestFile(const ParamNode& manifest, const std::string& dir, std::string_view key) {
  auto name = manifest.get<std::string>(key);
  if (!name) return std::unexpected(name.error());
  return dir + "/" + *name;
}

}  // namespace

Result<SceneDataset> SceneDataset::load(const std::string& dir) {
  const std::string manifestPath = dir + "/manifest.yaml";
  if (!fs::exists(manifestPath))
    return fail(ErrorCode::NotFound, manifestPath + ": missing - not a finished scene capture (imp capture-scene --out " +
                                         dir + " writes one)");
  auto manifest = config::loadYaml(manifestPath);
  if (!manifest) return std::unexpected(manifest.error());
  auto format = manifest->get<std::string>("format");
  if (!format) return std::unexpected(format.error());
  if (*format != kFormat) return manifest->at("format").value()->error("expected '" + std::string(kFormat) + "'");
  auto version = manifest->get<int>("version");
  if (!version) return std::unexpected(version.error());
  if (*version != kVersion) return manifest->at("version").value()->error("this imp reads version " + std::to_string(kVersion));
  auto count = manifest->get<int>("images");
  if (!count) return std::unexpected(count.error());
  SceneDataset ds;
  ds.dir = dir;
  ds.source = manifest->getOr<std::string>("source", "").value_or("");
  auto calibrationPath = manifestFile(*manifest, dir, "calibration");
  auto posesPath = manifestFile(*manifest, dir, "poses");
  auto proxyPath = manifestFile(*manifest, dir, "proxy");
  for (const auto* r : {&calibrationPath, &posesPath, &proxyPath})
    if (!*r) return std::unexpected(r->error());
  auto calibration = calibration::readStereo(*calibrationPath);
  if (!calibration) return std::unexpected(calibration.error());
  ds.calibration = *calibration;
  auto proxy = ProxyMesh::load(*proxyPath);
  if (!proxy) return std::unexpected(proxy.error());
  ds.proxy = std::move(*proxy);
  auto views = readPoses(*posesPath);
  if (!views) return std::unexpected(views.error());
  if (static_cast<int>(views->size()) != *count)
    return fail(ErrorCode::InvalidArgument, *posesPath + ": " + std::to_string(views->size()) + " poses, but " +
                                                manifestPath + " says images: " + std::to_string(*count));
  const cv::Size size(ds.calibration.left.width, ds.calibration.left.height);
  for (std::size_t i = 0; i < views->size(); ++i)
    if (auto s = checkPng(dir + "/" + (*views)[i].file, size, *posesPath + " line " + std::to_string(i + 2)); !s)
      return std::unexpected(s.error());
  ds.views = std::move(*views);
  return ds;
}

Result<cv::Mat> SceneDataset::image(std::size_t i) const {
  const std::string path = dir + "/" + views.at(i).file;
  cv::Mat img = cv::imread(path, cv::IMREAD_COLOR);
  if (img.empty()) return fail(ErrorCode::InvalidArgument, path + ": the PNG does not decode (corrupt or truncated)");
  if (img.cols != calibration.left.width || img.rows != calibration.left.height)
    return fail(ErrorCode::InvalidArgument, path + ": wrong image size");
  return img;
}

Result<DatasetWriter> DatasetWriter::create(const std::string& dir, const StereoCalibration& calibration,
                                            const ProxyMesh& proxy, std::string source) {
  if (fs::exists(dir + "/manifest.yaml"))
    return fail(ErrorCode::InvalidArgument, dir + ": already holds a scene capture (manifest.yaml); choose another "
                                                  "folder or remove it first");
  std::error_code ec;
  fs::create_directories(dir + "/images", ec);
  if (ec) return fail(ErrorCode::Io, dir + ": cannot create the dataset folder: " + ec.message());
  // The images go where the folder resolves: a link planted as images/ is not followed out
  // of the capture (issue 30, hostile pass 3, case 19), the check imp run's display makes.
  if (auto s = files::checkResolvesUnder(dir, dir + "/images", "scene capture images/"); !s)
    return std::unexpected(s.error());
  if (auto s = calibration::writeStereo(dir + "/calibration.yaml", calibration); !s) return std::unexpected(s.error());
  if (auto s = files::writeAtomically(dir + "/proxy.yaml", proxy.toYaml()); !s) return std::unexpected(s.error());
  DatasetWriter w;
  w.dir_ = dir;
  std::replace(source.begin(), source.end(), '"', '\'');  // it goes into the manifest quoted
  w.source_ = std::move(source);
  w.size_ = cv::Size(calibration.left.width, calibration.left.height);
  return w;
}

Status DatasetWriter::add(CapturedView view, const ImageView& bgr) {
  if (bgr.format != PixelFormat::Bgr8 || bgr.width != size_.width || bgr.height != size_.height)
    return fail(ErrorCode::InvalidArgument, "scene capture: images must be BGR at the calibration's size");
  char name[40];
  std::snprintf(name, sizeof name, "images/%06zu.png", views_.size());
  view.file = name;
  // Encoded here and written whole: a full disk is named as such and leaves no half PNG.
  std::vector<std::uint8_t> png;
  if (!cv::imencode(".png", toMat(bgr), png)) return fail(ErrorCode::Io, dir_ + "/" + view.file + ": cannot encode");
  if (auto s = files::writeAtomically(dir_ + "/" + view.file, std::string(png.begin(), png.end())); !s) return s;
  views_.push_back(std::move(view));
  return {};
}

Status DatasetWriter::finish() {
  std::ostringstream poses;
  poses << kPosesHeader << '\n';
  char row[320];
  for (std::size_t i = 0; i < views_.size(); ++i) {
    const CapturedView& v = views_[i];
    const Eigen::Quaterniond q(v.T_cam_board.linear());
    const Eigen::Vector3d t = v.T_cam_board.translation();
    std::snprintf(row, sizeof row, "%zu,%s,%s,%lld,%s,%.4f,%.9f,%.9f,%.9f,%.12f,%.12f,%.12f,%.12f\n", i, v.file.c_str(),
                  v.eye == 0 ? "left" : "right", static_cast<long long>(v.timestamp), v.tracking.c_str(), v.rmsPx,
                  t.x(), t.y(), t.z(), q.w(), q.x(), q.y(), q.z());
    poses << row;
  }
  if (auto s = files::writeAtomically(dir_ + "/poses.csv", poses.str()); !s) return s;
  std::ostringstream manifest;
  manifest << "# imp scene capture (dissertation 6.3.1): images of the background and the tracked camera poses\n"
           << "format: " << kFormat << "\nversion: " << kVersion << "\nimages: " << views_.size()
           << "\nimage_size: [" << size_.width << ", " << size_.height << "]\ncalibration: calibration.yaml"
           << "\nposes: poses.csv\nproxy: proxy.yaml\nsource: \"" << source_ << "\"\n";
  // Last and whole: a manifest on disk means everything it names is there.
  return files::writeAtomically(dir_ + "/manifest.yaml", manifest.str());
}

}  // namespace imp::ibr
