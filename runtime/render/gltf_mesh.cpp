#include "runtime/render/gltf_mesh.hpp"

#include <tiny_gltf.h>

#include <Eigen/Geometry>
#include <cstring>
#include <filesystem>

namespace imp::render {
namespace {

// Textures are not used: skip decoding them (and their failures).
bool ignoreImage(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) {
  return true;
}

Eigen::Isometry3d nodeTransform(const tinygltf::Node& node) {
  Eigen::Affine3d t = Eigen::Affine3d::Identity();
  if (node.matrix.size() == 16) {
    Eigen::Matrix4d m;
    for (int i = 0; i < 16; ++i) m(i % 4, i / 4) = node.matrix[static_cast<std::size_t>(i)];  // column-major
    t.matrix() = m;
  } else {
    if (node.translation.size() == 3) t.translate(Eigen::Vector3d(node.translation[0], node.translation[1], node.translation[2]));
    if (node.rotation.size() == 4)
      t.rotate(Eigen::Quaterniond(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]).normalized());
    if (node.scale.size() == 3) t.scale(Eigen::Vector3d(node.scale[0], node.scale[1], node.scale[2]));
  }
  Eigen::Isometry3d iso = Eigen::Isometry3d::Identity();
  iso.matrix() = t.matrix();  // scale is kept in the linear part: append() renormalises the normals
  return iso;
}

template <class T>
T load(const unsigned char* at) {
  T value;
  std::memcpy(&value, at, sizeof value);
  return value;
}

class Reader {
 public:
  Reader(const tinygltf::Model& model, std::string path) : model_(model), path_(std::move(path)) {}

  Status node(int index, const Eigen::Isometry3d& parent, int depth, Mesh& out) {
    if (index < 0 || static_cast<std::size_t>(index) >= model_.nodes.size() || depth > 64)
      return fail(ErrorCode::InvalidArgument, path_ + ": node " + std::to_string(index) + " does not exist (or the node tree loops)");
    const tinygltf::Node& n = model_.nodes[static_cast<std::size_t>(index)];
    const Eigen::Isometry3d t = parent * nodeTransform(n);
    if (n.mesh >= 0)
      if (auto s = mesh(n.mesh, t, out); !s) return s;
    for (int child : n.children)
      if (auto s = node(child, t, depth + 1, out); !s) return s;
    return {};
  }

 private:
  Status mesh(int index, const Eigen::Isometry3d& t, Mesh& out) {
    if (static_cast<std::size_t>(index) >= model_.meshes.size())
      return fail(ErrorCode::InvalidArgument, path_ + ": mesh " + std::to_string(index) + " does not exist");
    const auto& primitives = model_.meshes[static_cast<std::size_t>(index)].primitives;
    for (std::size_t p = 0; p < primitives.size(); ++p) {
      const std::string where = path_ + ": mesh " + std::to_string(index) + " primitive " + std::to_string(p);
      Mesh part;
      if (auto s = primitive(primitives[p], where, part); !s) return s;
      out.append(part, t);
    }
    return {};
  }

  // The float vec3 data of an accessor, or an error naming it.
  Result<std::vector<Eigen::Vector3f>> vec3(int accessor, const std::string& where) {
    auto view = access(accessor, TINYGLTF_TYPE_VEC3, where);
    if (!view) return std::unexpected(view.error());
    const auto& a = model_.accessors[static_cast<std::size_t>(accessor)];
    if (a.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT)
      return fail(ErrorCode::InvalidArgument, where + ": accessor " + std::to_string(accessor) + " is not float");
    std::vector<Eigen::Vector3f> v(a.count);
    for (std::size_t i = 0; i < a.count; ++i) std::memcpy(v[i].data(), view->first + i * view->second, 12);
    return v;
  }

  // Pointer to the first element and the stride, after bounds checks.
  Result<std::pair<const unsigned char*, std::size_t>> access(int index, int type, const std::string& where) {
    const std::string name = where + ": accessor " + std::to_string(index);
    if (index < 0 || static_cast<std::size_t>(index) >= model_.accessors.size())
      return fail(ErrorCode::InvalidArgument, name + " does not exist");
    const auto& a = model_.accessors[static_cast<std::size_t>(index)];
    if (a.type != type) return fail(ErrorCode::InvalidArgument, name + " has the wrong type");
    if (a.bufferView < 0 || static_cast<std::size_t>(a.bufferView) >= model_.bufferViews.size())
      return fail(ErrorCode::InvalidArgument, name + " has no buffer view (sparse accessors are not read)");
    const auto& view = model_.bufferViews[static_cast<std::size_t>(a.bufferView)];
    if (view.buffer < 0 || static_cast<std::size_t>(view.buffer) >= model_.buffers.size())
      return fail(ErrorCode::InvalidArgument, name + ": its buffer view names no buffer");
    const auto& buffer = model_.buffers[static_cast<std::size_t>(view.buffer)];
    const int componentBytes = tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(a.componentType));
    const int components = tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(a.type));
    if (componentBytes <= 0 || components <= 0)
      return fail(ErrorCode::InvalidArgument, name + " has an unknown component type");
    const std::size_t elementSize = static_cast<std::size_t>(componentBytes) * static_cast<std::size_t>(components);
    const std::size_t stride = view.byteStride != 0 ? view.byteStride : elementSize;
    // Counts, strides and offsets come from the file: each bounded by the buffer first, so
    // the sums below cannot wrap around and pass.
    const std::size_t size = buffer.data.size();
    if (a.count > size || stride > size || view.byteOffset > size || a.byteOffset > size)
      return fail(ErrorCode::InvalidArgument, name + " reads past its buffer");
    const std::size_t begin = view.byteOffset + a.byteOffset;
    if (a.count == 0 || begin + stride * (a.count - 1) + elementSize > size ||
        a.byteOffset + stride * (a.count - 1) + elementSize > view.byteLength)
      return fail(ErrorCode::InvalidArgument, name + " reads past its buffer (offset " + std::to_string(begin) + ")");
    return std::pair{buffer.data.data() + begin, stride};
  }

  Status primitive(const tinygltf::Primitive& prim, const std::string& where, Mesh& out) {
    if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != -1) return {};  // points and lines: not a surface
    auto pos = prim.attributes.find("POSITION");
    if (pos == prim.attributes.end()) return fail(ErrorCode::InvalidArgument, where + " has no POSITION");
    auto positions = vec3(pos->second, where);
    if (!positions) return std::unexpected(positions.error());
    std::vector<std::uint32_t> indices;
    if (prim.indices >= 0) {
      auto view = access(prim.indices, TINYGLTF_TYPE_SCALAR, where);
      if (!view) return std::unexpected(view.error());
      const auto& a = model_.accessors[static_cast<std::size_t>(prim.indices)];
      for (std::size_t i = 0; i < a.count; ++i) {
        const unsigned char* e = view->first + i * view->second;
        std::uint32_t value = 0;
        // memcpy: a buffer view may start at any byte (found by fuzzing: a misaligned uint16 load).
        if (a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE) value = *e;
        else if (a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) value = load<std::uint16_t>(e);
        else if (a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) value = load<std::uint32_t>(e);
        else return fail(ErrorCode::InvalidArgument, where + ": indices are not unsigned integers");
        if (value >= positions->size())
          return fail(ErrorCode::InvalidArgument, where + ": index " + std::to_string(value) + " is past the " +
                                                      std::to_string(positions->size()) + " vertices");
        indices.push_back(value);
      }
    } else {
      for (std::uint32_t i = 0; i < positions->size(); ++i) indices.push_back(i);
    }
    Eigen::Vector3f colour(0.8f, 0.8f, 0.8f);
    if (prim.material >= 0 && static_cast<std::size_t>(prim.material) < model_.materials.size()) {
      const auto& f = model_.materials[static_cast<std::size_t>(prim.material)].pbrMetallicRoughness.baseColorFactor;
      if (f.size() >= 3) colour = Eigen::Vector3f(static_cast<float>(f[0]), static_cast<float>(f[1]), static_cast<float>(f[2]));
    }
    // Flat normals per triangle: right for the faceted bodies of rapid prototypes, and
    // independent of whether the file has normals.
    for (std::size_t i = 0; i + 2 < indices.size(); i += 3) {
      const Eigen::Vector3f& a = (*positions)[indices[i]];
      const Eigen::Vector3f& b = (*positions)[indices[i + 1]];
      const Eigen::Vector3f& c = (*positions)[indices[i + 2]];
      Eigen::Vector3f n = (b - a).cross(c - a);
      n = n.norm() > 0 ? n.normalized() : Eigen::Vector3f::UnitZ();
      for (const Eigen::Vector3f* p : {&a, &b, &c}) {
        Vertex v{};
        for (int k = 0; k < 3; ++k) {
          v.pos[k] = (*p)[k];
          v.normal[k] = n[k];
          v.color[k] = colour[k];
        }
        out.indices.push_back(static_cast<std::uint32_t>(out.vertices.size()));
        out.vertices.push_back(v);
      }
    }
    return {};
  }

  const tinygltf::Model& model_;
  std::string path_;
};

}  // namespace

Result<Mesh> loadGltfMesh(const std::string& path) {
  if (!std::filesystem::exists(path)) return fail(ErrorCode::NotFound, path + ": no such glTF file");
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(&ignoreImage, nullptr);
  tinygltf::Model model;
  std::string err, warn;
  const bool binary = std::filesystem::path(path).extension() == ".glb";
  const bool ok = binary ? loader.LoadBinaryFromFile(&model, &err, &warn, path)
                         : loader.LoadASCIIFromFile(&model, &err, &warn, path);
  if (!ok) return fail(ErrorCode::InvalidArgument, path + ": not a valid glTF 2.0 file: " + (err.empty() ? warn : err));
  Mesh mesh;
  Reader reader(model, path);
  std::vector<int> roots;
  if (!model.scenes.empty()) {
    const int scene = model.defaultScene >= 0 ? model.defaultScene : 0;
    if (static_cast<std::size_t>(scene) >= model.scenes.size())  // found by fuzzing: .at() threw
      return fail(ErrorCode::InvalidArgument, path + ": scene " + std::to_string(scene) + " does not exist");
    roots = model.scenes[static_cast<std::size_t>(scene)].nodes;
  } else {
    for (int i = 0; i < static_cast<int>(model.nodes.size()); ++i) roots.push_back(i);
  }
  for (int root : roots)
    if (auto s = reader.node(root, Eigen::Isometry3d::Identity(), 0, mesh); !s) return std::unexpected(s.error());
  if (mesh.indices.empty()) return fail(ErrorCode::InvalidArgument, path + ": the default scene has no triangles");
  return mesh;
}

}  // namespace imp::render
