#pragma once
// A run config's `ibr:` section: the geometric proxy of the background and how
// `imp capture-scene` picks the views it keeps (dissertation §6.3.1).
//
//   ibr:
//     proxy: {spacing, planes, boxes, mesh}   # proxy_mesh.hpp
//     capture:
//       min_move_m: 0.03    # a view is kept when its camera is this far from every kept one
//       min_turn_deg: 4     # ... or looks at least this much away from each of them
//       max_images: 121
//       eyes: left          # left | both
//       max_rms_px: 1.5     # poses with a larger tracking residual are not kept
//       preview_every: 30   # frames between previews; 0 = none
#include "hal/param_tree.hpp"
#include "runtime/ibr/proxy_mesh.hpp"

namespace imp::ibr {

struct CaptureSettings {
  double minMoveM = 0.03;
  double minTurnDeg = 4;
  int maxImages = 121;
  bool bothEyes = false;
  double maxRmsPx = 1.5;
  int previewEvery = 30;
};

// The range of each capture setting, one check for `ibr.capture` and the command line's
// overrides alike (issue 30: --max-images 0, --min-move-m -1 and --min-turn-deg nan were
// taken while the config refused them): "" when `value` is in range, else what it must be.
enum class CaptureKey { MinMoveM, MinTurnDeg, MaxImages, MaxRmsPx, PreviewEvery };
std::string captureRangeProblem(CaptureKey key, double value);

struct IbrConfig {
  ProxyMesh proxy;
  CaptureSettings capture;
};

Result<IbrConfig> parseIbrConfig(const ParamNode& node);
Result<CaptureSettings> parseCaptureSettings(const ParamNode& node);

}  // namespace imp::ibr
