#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cctype>
#include <cmath>
#include <system_error>

#include "burrow/sim/mesh.hpp"
#include "text.hpp"

namespace burrow::sim {

namespace {

void appendNode(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent,
                TriangleMesh& out) {
  const aiMatrix4x4 T = parent * node.mTransformation;
  for (unsigned m = 0; m < node.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[m]];
    const auto base = static_cast<std::uint32_t>(out.vertices.size());
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D p = T * mesh.mVertices[v];
      out.vertices.emplace_back(p.x, p.y, p.z);
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) {
        continue;  // points and lines
      }
      out.triangles.push_back(
          {base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]});
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) {
    appendNode(scene, *node.mChildren[c], T, out);
  }
}

}  // namespace

std::expected<TriangleMesh, std::string> loadMesh(const std::filesystem::path& path, double scale,
                                                  const Transform3& pose) {
  const std::string name = path.string();
  if (!(scale > 0.0) || !std::isfinite(scale)) {
    return std::unexpected(detail::format("{}: scale must be finite and > 0, got {}", name, scale));
  }
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    return std::unexpected(detail::format("{}: no such file", name));
  }
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext != ".obj" && ext != ".stl" && ext != ".ply") {
    return std::unexpected(
        detail::format("{}: unsupported mesh format '{}' (use .obj, .stl or .ply)", name, ext));
  }

  Assimp::Importer importer;
  const aiScene* scene =
      importer.ReadFile(name, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices);
  if (scene == nullptr || scene->mRootNode == nullptr ||
      (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) != 0) {
    return std::unexpected(
        detail::format("{}: cannot read mesh: {}", name, importer.GetErrorString()));
  }

  TriangleMesh mesh;
  appendNode(*scene, *scene->mRootNode, aiMatrix4x4(), mesh);
  if (mesh.empty()) {
    return std::unexpected(detail::format("{}: the file contains no triangles", name));
  }
  for (auto& v : mesh.vertices) {
    if (!v.allFinite()) {
      return std::unexpected(detail::format("{}: non-finite vertex", name));
    }
    v = (pose * (scale * v.cast<double>())).cast<float>();
  }
  return mesh;
}

}  // namespace burrow::sim
