#include "runtime/app/calibrate_color.hpp"

#include <cstdio>
#include <fstream>
#include <iostream>
#include <opencv2/imgcodecs.hpp>

#include "runtime/app/command.hpp"
#include "runtime/calibration/color_images.hpp"
#include "runtime/core/file_write.hpp"
#include "runtime/core/image_write.hpp"

namespace imp::app {
namespace {

int usage(const std::string& message) {
  std::cerr << "imp calibrate color: " << message << "\n";
  return kExitUsage;
}

// The options' combinations the headless mode refuses; empty when they fit.
std::string headlessProblem(const CalibrateColorArgs& args) {
  if (!args.config.empty() || !args.keys.empty()) return "--config and --keys go with --live";
  if (args.images.empty())
    return "pass --image FILE... with --rect or --mask, or --live for the camera with a preview window";
  if (args.rect.empty() == args.masks.empty()) return "pass exactly one of --rect and --mask";
  if (!args.masks.empty() && args.masks.size() != args.images.size())
    return "--mask needs one mask per --image (" + std::to_string(args.images.size()) + " images, " +
           std::to_string(args.masks.size()) + " masks)";
  return {};
}

// The estimate: the preview PNG, the vision file, and the YAML (or JSON) on stdout.
int writeResult(const CalibrateColorArgs& args, const calibration::ColorCalibrationResult& result, const cv::Mat& first) {
  if (!args.preview.empty()) {
    if (auto s = files::writeImage(args.preview, calibration::tintKey(first, result.params)); !s)
      return reportError(s.error(), kExitFailure);
  }
  const std::string yaml = calibration::visionYaml(result, args.write, std::to_string(args.images.size()) + " image(s)");
  if (!args.write.empty()) {
    if (auto s = files::writeAtomically(args.write, yaml); !s) return reportError(s.error(), kExitFailure);
  }
  if (args.json) {
    std::printf("%s\n", calibration::colorCalibrationJson(result).c_str());
  } else {
    std::printf("%s", yaml.c_str());
    if (!args.write.empty()) std::printf("# written to %s\n", args.write.c_str());
  }
  return kExitOk;
}

}  // namespace

CLI::App* addCalibrateColor(CLI::App& calibrate, CalibrateColorArgs& args) {
  CLI::App* cmd = calibrate.add_subcommand("color", "Estimate the glove's key colour from marked images");
  cmd->add_option("--image", args.images, "Image(s) showing the glove (PNG/JPEG, as the camera sees it)");
  cmd->add_option("--mask", args.masks, "Mask image(s), one per --image: >= 128 glove, 0 background, between: ignored");
  cmd->add_option("--rect", args.rect, "Glove rectangle in every image: x y width height (pixels)")->expected(4);
  cmd->add_option("--threshold", args.threshold, "Threshold t of the score")->capture_default_str()->check(finiteWithin(0.001, 1));
  cmd->add_option("--write", args.write, "Write the result as a vision YAML file (keeps its fingertip section)");
  cmd->add_option("--preview", args.preview, "Write the first image with the key region tinted (PNG)");
  cmd->add_flag("--json", args.json, "Print machine-readable figures");
  cmd->add_flag("--live", args.live,
                "From the rig's camera with a preview window (needs a display): trackbars kh ks ki t; "
                "space samples --rect, s saves to --write (or the config's vision file), q/Esc quits");
  cmd->add_option("--config", args.config, "--live: run config whose rig camera to open (default: the sim rig)");
  cmd->add_option("--keys", args.keys, "--live: press these keys, one every few frames, instead of the keyboard");
  return cmd;
}

int calibrateColor(const CalibrateColorArgs& args) {
  if (args.live) {
    if (!args.images.empty() || !args.masks.empty()) return usage("--live reads the camera: drop --image/--mask");
    return calibrateColorLive(args);
  }
  if (const std::string problem = headlessProblem(args); !problem.empty()) return usage(problem);
  auto samples = calibration::sampleMarkedImages({args.images, args.masks, args.rect}, [](std::size_t done, std::size_t total) {
    std::fprintf(stderr, "\rimp calibrate color: %zu/%zu images read", done, total);
  });
  if (!samples) return usage(samples.error().message);
  std::fprintf(stderr, "\n");
  calibration::ColorCalibrationOptions options;
  options.threshold = args.threshold;
  auto result = calibration::calibrateColor(samples->sample, options);
  if (!result) return usage(result.error().message);
  return writeResult(args, *result, samples->first);
}

}  // namespace imp::app
