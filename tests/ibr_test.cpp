// The image-based background's numbers (no GL): the proxy sampled as a regular mesh,
// the camera each vertex takes and the blend weights against hand-computed cases, the
// triangles drawn for a removal mask with their ring, the capture's viewpoint rule.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "runtime/core/yaml_loader.hpp"
#include "runtime/ibr/blend_field.hpp"
#include "runtime/ibr/capture_selector.hpp"
#include "runtime/ibr/ibr_config.hpp"
#include "runtime/ibr/ibr_region.hpp"
#include "test_config.hpp"

namespace imp::ibr {
namespace {

Result<ProxyMesh> proxyFrom(const std::string& yaml) {
  auto node = config::parseYaml(yaml, "proxy_test.yaml");
  if (!node) return std::unexpected(node.error());
  return ProxyMesh::parse(*node);
}

std::string errorOf(const std::string& yaml) {
  auto mesh = proxyFrom(yaml);
  EXPECT_FALSE(mesh.has_value()) << yaml;
  return mesh ? std::string() : mesh.error().message;
}

// A camera at `centre` looking at `target` (z forward, x right, y down; board z up).
Eigen::Isometry3d cameraAt(const Eigen::Vector3d& centre, const Eigen::Vector3d& target) {
  const Eigen::Vector3d z = (target - centre).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Isometry3d T_board_cam = Eigen::Isometry3d::Identity();
  T_board_cam.linear() << x, y, z;
  T_board_cam.translation() = centre;
  return T_board_cam.inverse();
}

CameraIntrinsics pinhole() {
  CameraIntrinsics in;
  in.width = 800;
  in.height = 600;
  in.K << 560, 0, 400, 0, 560, 300, 0, 0, 1;
  return in;
}

TEST(ProxyMesh, APlaneIsSampledAsARegularGridOfTriangles) {
  auto mesh = proxyFrom("spacing: 0.1\nplanes: [{name: desk, origin: [0, 0, 0], u: [0.4, 0, 0], v: [0, 0.3, 0]}]");
  ASSERT_TRUE(mesh) << mesh.error().message;
  EXPECT_EQ(mesh->vertices.size(), 5u * 4u);   // 4 x 3 cells
  EXPECT_EQ(mesh->triangles.size(), 2u * 12u);
  for (const auto& t : mesh->triangles) {      // right isoceles triangles of 0.1 m legs
    const double area = 0.5 * (mesh->vertices[t[1]] - mesh->vertices[t[0]]).cross(mesh->vertices[t[2]] - mesh->vertices[t[0]]).norm();
    EXPECT_NEAR(area, 0.005, 1e-12);
  }
}

TEST(ProxyMesh, PlanesThatMeetShareTheirEdgeVerticesAndABoxHasFiveFaces) {
  auto mesh = proxyFrom(R"(spacing: 0.1
planes:
  - {name: desk, origin: [0, 0, 0], u: [0.2, 0, 0], v: [0, 0.2, 0]}
  - {name: wall, origin: [0, 0.2, 0], u: [0.2, 0, 0], v: [0, 0, 0.2]}
)");
  ASSERT_TRUE(mesh) << mesh.error().message;
  EXPECT_EQ(mesh->vertices.size(), 9u + 9u - 3u);  // the shared edge's three vertices once
  auto box = proxyFrom("spacing: 0.1\nboxes: [{name: b, position: [0, 0, 0], size: [0.1, 0.1, 0.1]}]");
  ASSERT_TRUE(box) << box.error().message;
  EXPECT_EQ(box->triangles.size(), 10u);            // five faces of one cell each
  EXPECT_EQ(box->vertices.size(), 8u);              // welded corners
}

TEST(ProxyMesh, AMeshIsSubdividedToTheSpacingAndReadsBackAsItIs) {
  auto mesh = proxyFrom("spacing: 0.1\nmesh: {vertices: [[0, 0, 0], [0.2, 0, 0], [0, 0.2, 0]], triangles: [[0, 1, 2]]}");
  ASSERT_TRUE(mesh) << mesh.error().message;
  EXPECT_EQ(mesh->triangles.size(), 4u);  // legs 0.2 m: cut in two along each
  EXPECT_EQ(mesh->vertices.size(), 6u);
  auto back = proxyFrom(mesh->toYaml());
  ASSERT_TRUE(back) << back.error().message;
  ASSERT_EQ(back->vertices.size(), mesh->vertices.size());
  EXPECT_EQ(back->triangles, mesh->triangles);
  for (std::size_t i = 0; i < mesh->vertices.size(); ++i)
    EXPECT_LT((back->vertices[i] - mesh->vertices[i]).norm(), 1e-6);
}

TEST(ProxyMesh, BadProxiesNameTheKey) {
  EXPECT_NE(errorOf("planes: [{origin: [0, 0, 0], u: [1, 0, 0], v: [0, 1, 0]}]").find("spacing"), std::string::npos);
  EXPECT_NE(errorOf("spacing: 0.1\nplanes: [{origin: [0, 0, 0], u: [1, 0, 0], v: [2, 0, 0]}]").find("planes[0]"),
            std::string::npos);
  EXPECT_NE(errorOf("spacing: 0.1\nplanes: [{origin: [0, 0], u: [1, 0, 0], v: [0, 1, 0]}]").find("planes[0].origin"),
            std::string::npos);
  EXPECT_NE(errorOf("spacing: 0.1\nplane: []").find("unknown key 'plane'"), std::string::npos);
  EXPECT_NE(errorOf("spacing: 0.1\nboxes: [{position: [0, 0, 0], size: [0.1, -0.1, 0.1]}]").find("boxes[0].size"),
            std::string::npos);
  EXPECT_NE(errorOf("mesh: {vertices: [[0, 0, 0]], triangles: [[0, 1, 2]]}").find("mesh.triangles[0]"), std::string::npos);
  EXPECT_NE(errorOf("spacing: 0.1").find("no surface"), std::string::npos);
}

TEST(ProxyMesh, TheHapticDeskProxyLoads) {
  auto mesh = ProxyMesh::load(test::configPath("scenes/haptic-desk-proxy.yaml"));
  ASSERT_TRUE(mesh) << mesh.error().message;
  EXPECT_GT(mesh->vertices.size(), 500u);
  EXPECT_LT(mesh->vertices.size(), 3000u);
}

// Three cameras on a line 0.5 m above the origin; the vertex is the origin. Seen from
// above the origin, the camera straight above is at angle 0; seen from x = 0.3, the one
// at x = 0.2 is nearer in angle than the one at 0.
TEST(BlendField, EachVertexTakesTheCameraOfSmallestAngle) {
  const CameraIntrinsics in = pinhole();
  const Eigen::Vector3d X = Eigen::Vector3d::Zero();
  std::vector<SourceView> sources;
  for (double x : {-0.2, 0.0, 0.2}) sources.push_back({cameraAt({x, 0, 0.5}, X), &in, 0});
  EXPECT_EQ(chooseSource(X, {0.0, 0.0, 0.7}, sources, 1), 1);
  EXPECT_EQ(chooseSource(X, {0.3, 0.0, 0.5}, sources, 1), 2);
  EXPECT_EQ(chooseSource(X, {-0.12, 0.0, 0.5}, sources, 1), 0);  // -0.12 is nearer -0.2 than 0 in angle
  // The angles, by hand: atan(0.2 / 0.5) between the rays from above and from x = 0.2.
  EXPECT_NEAR(rayAngle(X, {0, 0, 0.5}, {0.2, 0, 0.5}), std::atan(0.2 / 0.5), 1e-12);
}

TEST(BlendField, ACameraThatDoesNotSeeTheVertexIsNotChosen) {
  const CameraIntrinsics in = pinhole();
  const Eigen::Vector3d X(0.0, 0.0, 0.0);
  std::vector<SourceView> sources;
  // Right above X but looking far away: X is outside its image.
  sources.push_back({cameraAt({0.0, 0.0, 0.5}, {3.0, 0.0, 0.5}), &in, 0});
  sources.push_back({cameraAt({0.3, 0.0, 0.5}, X), &in, 0});  // looking at X, at a larger angle
  EXPECT_EQ(chooseSource(X, {0.0, 0.0, 0.6}, sources, 1), 1);
  sources.pop_back();
  EXPECT_EQ(chooseSource(X, {0.0, 0.0, 0.6}, sources, 1), -1);
  // Behind a camera does not count either.
  sources[0] = {cameraAt({0.0, 0.0, 0.5}, {0.0, 0.0, 1.5}), &in, 0};
  EXPECT_EQ(chooseSource(X, {0.0, 0.0, 0.6}, sources, 1), -1);
}

// §3.2.5: W_a = {1,0,0}, W_b = {0,1,0}, W_c = {0,0,1} interpolated; a camera chosen by
// two vertices takes both their shares.
TEST(BlendField, BlendWeightsAreTheBarycentricSharesOfEachVertexCamera) {
  const auto centroid = blendWeights({4, 7, 9}, Eigen::Vector3d::Constant(1.0 / 3));
  ASSERT_EQ(centroid.size(), 3u);
  for (const SourceWeight& w : centroid) EXPECT_NEAR(w.weight, 1.0 / 3, 1e-12);
  const auto shared = blendWeights({7, 4, 7}, Eigen::Vector3d(0.5, 0.3, 0.2));
  ASSERT_EQ(shared.size(), 2u);
  EXPECT_EQ(shared[0].source, 4);
  EXPECT_NEAR(shared[0].weight, 0.3, 1e-12);
  EXPECT_EQ(shared[1].source, 7);
  EXPECT_NEAR(shared[1].weight, 0.7, 1e-12);
  const auto vertex = blendWeights({2, 2, 2}, Eigen::Vector3d(0.1, 0.6, 0.3));
  ASSERT_EQ(vertex.size(), 1u);
  EXPECT_NEAR(vertex[0].weight, 1.0, 1e-12);
}

TEST(BlendField, NeighbouringSourcesHaveDistinctColours) {
  for (int i = 0; i < 20; ++i) {
    const Eigen::Vector3f a = sourceColour(i), b = sourceColour(i + 1);
    EXPECT_GT((a - b).norm(), 0.2f) << i;
    EXPECT_GE(a.minCoeff(), 0.0f);
    EXPECT_LE(a.maxCoeff(), 1.0f);
  }
}

// A 4 x 1 strip of cells, eight triangles, projected 100 px per cell; the mask covers
// a blob inside the second cell only (no vertex): that cell's two triangles are the
// subset, the triangles of cells one and three that touch their vertices the ring.
TEST(IbrRegion, TheSubsetIsWhereTheMaskReachesAndTheRingSharesItsVertices) {
  auto mesh = proxyFrom("spacing: 1\nplanes: [{name: strip, origin: [0, 0, 0], u: [4, 0, 0], v: [0, 1, 0]}]");
  ASSERT_TRUE(mesh) << mesh.error().message;
  std::vector<ProjectedVertex> projected;
  for (const Eigen::Vector3d& v : mesh->vertices) projected.push_back({Eigen::Vector2d(50 + 100 * v.x(), 50 + 100 * v.y()), true});
  std::vector<std::uint8_t> pixels(500 * 200, 0);
  for (int y = 90; y < 110; ++y)
    for (int x = 185; x < 215; ++x) pixels[static_cast<std::size_t>(y) * 500 + x] = 255;
  const ImageView mask{500, 200, 500, PixelFormat::Gray8, pixels.data()};
  MaskGrid grid;
  grid.build(mask, 8);
  DrawSet draw;
  selectTriangles(*mesh, projected, &grid, draw);
  ASSERT_EQ(draw.core, 2u);
  std::set<std::uint32_t> coreVertices;
  for (std::size_t i = 0; i < draw.core; ++i)
    for (std::uint32_t v : mesh->triangles[draw.triangles[i]]) coreVertices.insert(v);
  EXPECT_EQ(coreVertices.size(), 4u);  // the cell's corners, x = 1 and 2
  for (std::size_t v = 0; v < mesh->vertices.size(); ++v) {
    const double x = mesh->vertices[v].x();
    EXPECT_EQ(draw.alpha[v], (x == 1 || x == 2) ? 1.0f : 0.0f) << "vertex at x = " << x;
  }
  // Every triangle of cells 0 and 2 has a vertex at x = 1 or x = 2; cell 3 has none.
  EXPECT_EQ(draw.triangles.size() - draw.core, 4u);
  for (std::size_t i = draw.core; i < draw.triangles.size(); ++i) {
    double maxX = 0;
    for (std::uint32_t v : mesh->triangles[draw.triangles[i]]) maxX = std::max(maxX, mesh->vertices[v].x());
    EXPECT_LE(maxX, 3.0);
  }
}

TEST(IbrRegion, AVertexInTheMaskMakesItsTrianglesTheSubsetAndNoMaskMeansAll) {
  auto mesh = proxyFrom("spacing: 1\nplanes: [{name: strip, origin: [0, 0, 0], u: [4, 0, 0], v: [0, 1, 0]}]");
  ASSERT_TRUE(mesh);
  std::vector<ProjectedVertex> projected;
  for (const Eigen::Vector3d& v : mesh->vertices) projected.push_back({Eigen::Vector2d(50 + 100 * v.x(), 50 + 100 * v.y()), true});
  std::vector<std::uint8_t> pixels(500 * 200, 0);
  pixels[static_cast<std::size_t>(50) * 500 + 350] = 255;  // the vertex (3, 0)
  MaskGrid grid;
  grid.build({500, 200, 500, PixelFormat::Gray8, pixels.data()}, 8);
  DrawSet draw;
  selectTriangles(*mesh, projected, &grid, draw);
  for (std::size_t i = 0; i < draw.core; ++i) {
    const auto& t = mesh->triangles[draw.triangles[i]];
    EXPECT_TRUE(std::any_of(t.begin(), t.end(), [&](std::uint32_t v) { return mesh->vertices[v] == Eigen::Vector3d(3, 0, 0); }));
  }
  EXPECT_GE(draw.core, 1u);
  projected[0].inFront = false;  // a vertex behind the camera takes its (two) triangles out
  selectTriangles(*mesh, projected, nullptr, draw);
  EXPECT_EQ(draw.core, mesh->triangles.size() - 2);
  EXPECT_EQ(draw.triangles.size(), draw.core);
}

TEST(CaptureSelector, AViewIsKeptWhenItMovedOrTurnedEnough) {
  CaptureSettings settings;
  settings.minMoveM = 0.03;
  settings.minTurnDeg = 4;
  settings.maxImages = 3;
  CaptureSelector selector(settings);
  const Eigen::Vector3d target(0, 0.2, 0);
  const Eigen::Isometry3d first = cameraAt({0, -0.4, 0.4}, target);
  ASSERT_TRUE(selector.addsViewpoint(first));
  selector.keep(first);
  EXPECT_FALSE(selector.addsViewpoint(cameraAt({0.01, -0.4, 0.4}, target)));  // 1 cm, 1 degree
  EXPECT_TRUE(selector.addsViewpoint(cameraAt({0.05, -0.4, 0.4}, target)));   // 5 cm
  EXPECT_TRUE(selector.addsViewpoint(cameraAt({0.0, -0.4, 0.4}, {0.1, 0.2, 0})));  // turned ~9 degrees
  selector.keep(cameraAt({0.05, -0.4, 0.4}, target));
  selector.keep(cameraAt({0.10, -0.4, 0.4}, target));
  EXPECT_TRUE(selector.full());
  EXPECT_FALSE(selector.addsViewpoint(cameraAt({0.3, -0.4, 0.4}, target)));
}

TEST(IbrConfig, CaptureKeysAreChecked) {
  auto parse = [](const std::string& yaml) {
    auto node = config::parseYaml(yaml, "ibr_test.yaml");
    EXPECT_TRUE(node);
    return parseCaptureSettings(*node);
  };
  auto good = parse("{min_move_m: 0.05, eyes: both, max_images: 40}");
  ASSERT_TRUE(good) << good.error().message;
  EXPECT_TRUE(good->bothEyes);
  EXPECT_EQ(good->maxImages, 40);
  for (auto [yaml, key] : {std::pair{"{eyes: right}", "eyes"}, {"{max_images: 0}", "max_images"},
                           {"{min_move: 1}", "unknown key 'min_move'"}, {"{max_rms_px: 0}", "max_rms_px"}}) {
    auto bad = parse(yaml);
    ASSERT_FALSE(bad) << yaml;
    EXPECT_NE(bad.error().message.find(key), std::string::npos) << bad.error().message;
  }
}

}  // namespace
}  // namespace imp::ibr
