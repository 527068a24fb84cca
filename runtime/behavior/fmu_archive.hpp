#pragma once
// An .fmu opened for use: every member read whole and checked against the size and CRC-32 the
// archive gives for it, unpacked into a private temp dir (removed with this object, and on any
// error), its modelDescription.xml parsed, the linux64 binary located. Every error names the
// FMU file.
#include <memory>
#include <string>

#include "runtime/behavior/model_description.hpp"

namespace imp::behavior {

class FmuArchive {
 public:
  static Result<std::unique_ptr<FmuArchive>> open(const std::string& fmuPath);
  ~FmuArchive();
  FmuArchive(const FmuArchive&) = delete;
  FmuArchive& operator=(const FmuArchive&) = delete;

  const std::string& fmuPath() const { return fmuPath_; }
  const std::string& label() const { return label_; }  // the FMU's file name, for messages
  const std::string& unpackDir() const { return dir_; }
  const std::string& binaryPath() const { return binary_; }
  // file:// URI of resources/ as fmi2Instantiate wants it: absolute, percent-encoded (RFC 3986),
  // so a temp dir with '%', ' ' or '#' reaches the FMU as the same path.
  std::string resourceUri() const;
  const ModelDescription& model() const { return model_; }

 private:
  FmuArchive() = default;
  std::string fmuPath_, label_, dir_, binary_;
  ModelDescription model_;
};

// The platform folder this host loads from (FMI 2.0: binaries/<platform>/<modelIdentifier>.so).
inline constexpr const char* kFmuPlatform = "linux64";

}  // namespace imp::behavior
