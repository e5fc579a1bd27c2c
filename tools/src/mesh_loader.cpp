#include "mesh_loader.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace lfr::tools {
namespace {

expected<lf::Texture, std::string> load_texture(const aiScene& scene, const std::string& model_dir,
                                                const std::string& reference) {
  cv::Mat image;
  if (const aiTexture* embedded = scene.GetEmbeddedTexture(reference.c_str())) {
    if (embedded->mHeight != 0) {
      return unexpected(std::string("uncompressed embedded textures are not supported"));
    }
    const cv::Mat bytes(1, static_cast<int>(embedded->mWidth), CV_8UC1, embedded->pcData);
    image = cv::imdecode(bytes, cv::IMREAD_COLOR);
  } else {
    std::string name = reference;
    std::replace(name.begin(), name.end(), '\\', '/');
    const std::filesystem::path path = std::filesystem::path(model_dir) / name;
    image = cv::imread(path.string(), cv::IMREAD_COLOR);
    if (image.empty()) {
      return unexpected("cannot read texture " + path.string());
    }
  }
  if (image.empty()) {
    return unexpected("cannot decode texture " + reference);
  }
  cv::cvtColor(image, image, cv::COLOR_BGR2RGB);
  lf::Texture t;
  t.width = static_cast<std::uint32_t>(image.cols);
  t.height = static_cast<std::uint32_t>(image.rows);
  t.rgb.resize(std::size_t{t.width} * t.height * 3);
  for (int y = 0; y < image.rows; ++y) {
    std::memcpy(t.rgb.data() + std::size_t(y) * t.width * 3, image.ptr(y),
                std::size_t{t.width} * 3);
  }
  return t;
}

}  // namespace

expected<lf::Mesh, std::string> load_mesh(const std::string& path, float scale) {
  if (!(scale > 0.0f) || !std::isfinite(scale)) {
    return unexpected(std::string("--scale must be a positive number of metres per model unit"));
  }
  if (!std::filesystem::is_regular_file(path)) {
    return unexpected("no such model file: " + path);
  }
  Assimp::Importer importer;
  // Node transforms baked in, so the mesh is in one model frame; UVs flipped to image rows.
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                aiProcess_PreTransformVertices | aiProcess_FlipUVs | aiProcess_SortByPType);
  if (scene == nullptr || scene->mRootNode == nullptr) {
    return unexpected("cannot load " + path + ": " + importer.GetErrorString());
  }
  const std::string dir = std::filesystem::path(path).parent_path().string();
  lf::Mesh mesh;
  std::vector<int> texture_of_material(scene->mNumMaterials, -1);
  std::map<std::string, int> texture_index;
  for (unsigned m = 0; m < scene->mNumMaterials; ++m) {
    const aiMaterial* mat = scene->mMaterials[m];
    lf::MeshMaterial out;
    aiColor3D kd(0.8f, 0.8f, 0.8f);
    mat->Get(AI_MATKEY_COLOR_DIFFUSE, kd);
    out.diffuse = {kd.r, kd.g, kd.b};
    aiString tex;
    if (mat->GetTexture(aiTextureType_DIFFUSE, 0, &tex) == AI_SUCCESS && tex.length > 0) {
      const std::string ref = tex.C_Str();
      auto it = texture_index.find(ref);
      if (it == texture_index.end()) {
        auto loaded = load_texture(*scene, dir, ref);
        if (!loaded) {
          return unexpected(loaded.error());
        }
        it = texture_index.emplace(ref, static_cast<int>(mesh.textures.size())).first;
        mesh.textures.push_back(std::move(*loaded));
      }
      out.texture = it->second;
    }
    mesh.materials.push_back(out);
  }
  if (mesh.materials.empty()) {
    mesh.materials.push_back({});
  }
  bool any_uv = false;
  bool any_colour = false;
  for (unsigned i = 0; i < scene->mNumMeshes; ++i) {
    any_uv = any_uv || scene->mMeshes[i]->HasTextureCoords(0);
    any_colour = any_colour || scene->mMeshes[i]->HasVertexColors(0);
  }
  for (unsigned i = 0; i < scene->mNumMeshes; ++i) {
    const aiMesh* m = scene->mMeshes[i];
    if ((m->mPrimitiveTypes & aiPrimitiveType_TRIANGLE) == 0) {
      continue;  // points and lines carry no surface
    }
    const auto base = static_cast<std::uint32_t>(mesh.positions.size());
    for (unsigned v = 0; v < m->mNumVertices; ++v) {
      const aiVector3D& p = m->mVertices[v];
      mesh.positions.emplace_back(p.x * scale, p.y * scale, p.z * scale);
      if (any_uv) {
        mesh.uvs.emplace_back(m->HasTextureCoords(0)
                                  ? glm::vec2(m->mTextureCoords[0][v].x, m->mTextureCoords[0][v].y)
                                  : glm::vec2(0.0f));
      }
      if (any_colour) {
        mesh.colours.emplace_back(
            m->HasVertexColors(0)
                ? glm::vec3(m->mColors[0][v].r, m->mColors[0][v].g, m->mColors[0][v].b)
                : glm::vec3(0.8f));
      }
    }
    for (unsigned f = 0; f < m->mNumFaces; ++f) {
      const aiFace& face = m->mFaces[f];
      if (face.mNumIndices != 3) {
        continue;
      }
      mesh.triangles.push_back(
          {base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]});
      mesh.triangle_materials.push_back(
          m->mMaterialIndex < mesh.materials.size() ? m->mMaterialIndex : 0);
    }
  }
  if (mesh.triangles.empty()) {
    return unexpected("no triangles in " + path);
  }
  if (!mesh.is_consistent()) {
    return unexpected("inconsistent mesh data in " + path);
  }
  return mesh;
}

}  // namespace lfr::tools
