#include "runtime/render/render_config.hpp"

#include <filesystem>

#include "runtime/core/geometry_params.hpp"
#include "runtime/render/gltf_mesh.hpp"

namespace imp::render {

namespace {
constexpr std::uintmax_t kMaxModelBytes = 256u << 20;
}  // namespace

Result<RenderConfig> RenderConfig::parse(const ParamNode& n) {
  RenderConfig c;
  if (auto s = n.checkKeys({"enabled", "headless_platform", "headless_device", "debug_overlay", "highlight_hovered", "hand_in_front",
                            "near_m", "far_m", "model"});
      !s)
    return std::unexpected(s.error());
  auto enabled = n.getOr<bool>("enabled", true);
  auto platform = n.getOr<std::string>("headless_platform", "auto");
  auto device = n.getOr<std::string>("headless_device", "");
  auto overlay = n.getOr<bool>("debug_overlay", false);
  auto highlight = n.getOr<bool>("highlight_hovered", true);
  auto hand = n.getOr<bool>("hand_in_front", true);
  auto nearM = n.getOr<double>("near_m", 0.02);
  auto farM = n.getOr<double>("far_m", 20.0);
  for (const Error* e : {enabled ? nullptr : &enabled.error(), platform ? nullptr : &platform.error(),
                         device ? nullptr : &device.error(),
                         overlay ? nullptr : &overlay.error(), highlight ? nullptr : &highlight.error(),
                         hand ? nullptr : &hand.error(), nearM ? nullptr : &nearM.error(), farM ? nullptr : &farM.error()})
    if (e != nullptr) return std::unexpected(*e);
  if (*nearM <= 0 || *farM <= *nearM) return n.error("needs 0 < near_m < far_m");
  c.enabled = *enabled;
  c.headlessPlatform = *platform;
  c.headlessDevice = *device;
  c.debugOverlay = *overlay;
  c.compositor.highlightHovered = *highlight;
  c.compositor.handInFront = *hand;
  c.compositor.nearM = *nearM;
  c.compositor.farM = *farM;
  if (const ParamNode* model = n.find("model")) {
    if (auto s = model->checkKeys({"file", "position", "rpy_deg"}); !s) return std::unexpected(s.error());
    auto file = model->get<std::string>("file");
    if (!file) return std::unexpected(file.error());
    std::filesystem::path path(*file);
    if (path.is_relative() && !model->file().empty() && model->file().rfind("embedded:", 0) != 0)
      path = std::filesystem::path(model->file()).parent_path() / path;
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec))
      return model->at("file").value()->error("'" + path.string() + "' is not a glTF file (missing, or a directory)");
    if (std::filesystem::file_size(path, ec) > kMaxModelBytes)
      return model->at("file").value()->error("'" + path.string() + "' is over " +
                                              std::to_string(kMaxModelBytes >> 20) + " MiB, more than a product body needs");
    // Read once here so that a broken body is a config error naming the key (exit 2), not
    // a failure of the compositor after the devices are open.
    if (auto mesh = loadGltfMesh(path.string()); !mesh) return model->at("file").value()->error(mesh.error().message);
    c.compositor.modelFile = path.string();
    if (model->has("position")) {
      auto pose = config::parsePose(*model);
      if (!pose) return std::unexpected(pose.error());
      c.compositor.T_prototype_model = *pose;
    }
  }
  return c;
}

}  // namespace imp::render
