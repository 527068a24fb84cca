#pragma once
// A product body from a glTF 2.0 file (.gltf or .glb) through tinygltf: the default
// scene's triangle primitives with their node transforms and base colours, as one
// plain mesh. Textures are not read (the body is shaded by its base colour).
#include <string>

#include "hal/result.hpp"
#include "runtime/render/mesh.hpp"

namespace imp::render {

// Errors name the file, and the mesh/primitive/accessor that is wrong.
Result<Mesh> loadGltfMesh(const std::string& path);

}  // namespace imp::render
