#pragma once
// The coverage map of a scene capture (dissertation §6.3.1: "a well-sampled dataset
// will assure a good density over the entire required region"): the captured camera
// centres and viewing directions seen from above and from the side, each in its blend
// field colour (blend_field.hpp sourceColour), over the proxy's vertices - grey where
// some capture sees the vertex, red where none does (a hole to fill).
#include <opencv2/core.hpp>
#include <span>

#include "runtime/ibr/blend_field.hpp"
#include "runtime/ibr/proxy_mesh.hpp"

namespace imp::ibr {

struct Coverage {
  cv::Mat image;               // BGR, the two views side by side with a caption
  std::size_t seenVertices = 0;  // proxy vertices some capture sees
};

Coverage coverageMap(std::span<const SourceView> sources, const ProxyMesh& proxy);

}  // namespace imp::ibr
