// A product body (render.model.file) through the model loader: tinygltf, then our reading of
// scenes, nodes, accessors and materials. Input starting with the GLB magic is a .glb file.
#include <cstring>

#include "runtime/render/gltf_mesh.hpp"
#include "tests/fuzz/fuzz_input.hpp"

IMP_FUZZ_ENTRY {
  static imp::fuzz::ScratchFile glb(".glb"), gltf(".gltf");
  const bool binary = size >= 4 && std::memcmp(data, "glTF", 4) == 0;
  auto mesh = imp::render::loadGltfMesh((binary ? glb : gltf).write(data, size));
  if (!mesh) return 0;
  for (std::uint32_t i : mesh->indices)
    if (i >= mesh->vertices.size()) std::abort();
  return 0;
}
