#include "robot_geometry.h"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <meshoptimizer.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <future>
#include <map>
#include <mutex>
#include <numbers>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace lw::render {

std::size_t RobotGeometry::vertexCount() const {
  std::size_t n = 0;
  for (const auto& v : visuals) n += meshes[std::size_t(v.mesh)].vertexCount();
  return n;
}

std::size_t RobotGeometry::triangleCount() const {
  std::size_t n = 0;
  for (const auto& v : visuals) n += meshes[std::size_t(v.mesh)].indices.size() / 3;
  return n;
}

namespace {
void pushVertex(MeshData& m, const Eigen::Vector3f& p, const Eigen::Vector3f& n, float u = 0, float v = 0) {
  m.vertices.insert(m.vertices.end(), {p.x(), p.y(), p.z(), n.x(), n.y(), n.z(), u, v});
}
}  // namespace

MeshData boxMesh() {
  MeshData m;
  for (int axis = 0; axis < 3; ++axis)
    for (int sign = -1; sign <= 1; sign += 2) {
      Eigen::Vector3f n = Eigen::Vector3f::Zero();
      n[axis] = float(sign);
      const Eigen::Vector3f a = Eigen::Vector3f::Unit((axis + 1) % 3), b = Eigen::Vector3f::Unit((axis + 2) % 3);
      const auto base = std::uint32_t(m.vertexCount());
      for (int k = 0; k < 4; ++k) {
        const float s = (k == 1 || k == 2) ? 0.5f : -0.5f, t = (k >= 2) ? 0.5f : -0.5f;
        pushVertex(m, 0.5f * n + s * a + t * b, n);
      }
      if (sign > 0) m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
      else m.indices.insert(m.indices.end(), {base, base + 2, base + 1, base, base + 3, base + 2});
    }
  return m;
}

MeshData cylinderMesh(int segments) {
  MeshData m;
  const float tau = 2.0f * std::numbers::pi_v<float>;
  for (int i = 0; i <= segments; ++i) {
    const float a = tau * float(i) / float(segments);
    const Eigen::Vector3f n(std::cos(a), std::sin(a), 0);
    pushVertex(m, n + Eigen::Vector3f(0, 0, -0.5f), n);
    pushVertex(m, n + Eigen::Vector3f(0, 0, 0.5f), n);
  }
  for (int i = 0; i < segments; ++i) {
    const auto b = std::uint32_t(2 * i);
    m.indices.insert(m.indices.end(), {b, b + 2, b + 1, b + 1, b + 2, b + 3});
  }
  for (int cap = -1; cap <= 1; cap += 2) {
    const Eigen::Vector3f n(0, 0, float(cap));
    const auto centre = std::uint32_t(m.vertexCount());
    pushVertex(m, 0.5f * n, n);
    for (int i = 0; i <= segments; ++i) {
      const float a = tau * float(i) / float(segments);
      pushVertex(m, Eigen::Vector3f(std::cos(a), std::sin(a), 0.5f * float(cap)), n);
    }
    for (int i = 0; i < segments; ++i) {
      const auto a = centre + 1 + std::uint32_t(i);
      if (cap > 0) m.indices.insert(m.indices.end(), {centre, a, a + 1});
      else m.indices.insert(m.indices.end(), {centre, a + 1, a});
    }
  }
  return m;
}

MeshData sphereMesh(int rings, int segments) {
  MeshData m;
  const float pi = std::numbers::pi_v<float>;
  for (int r = 0; r <= rings; ++r) {
    const float phi = pi * float(r) / float(rings);
    for (int s = 0; s <= segments; ++s) {
      const float theta = 2 * pi * float(s) / float(segments);
      const Eigen::Vector3f n(std::sin(phi) * std::cos(theta), std::sin(phi) * std::sin(theta), std::cos(phi));
      pushVertex(m, n, n);
    }
  }
  for (int r = 0; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      const auto a = std::uint32_t(r * (segments + 1) + s), b = a + std::uint32_t(segments + 1);
      m.indices.insert(m.indices.end(), {a, b, a + 1, a + 1, b, b + 1});
    }
  return m;
}

RobotGeometry primitiveGeometry(const lw::RobotModel& model) {
  RobotGeometry g;
  g.meshes = {boxMesh(), cylinderMesh(), sphereMesh()};
  const Eigen::Vector3f tints[3] = {{0.85f, 0.55f, 0.25f}, {0.55f, 0.58f, 0.62f}, {0.25f, 0.25f, 0.28f}};
  for (int k = 0; k < 3; ++k) g.meshes[std::size_t(k)].colour = tints[k];
  for (const auto& prim : model.collisions) {
    VisualInstance v;
    v.body = prim.body;
    v.body_to_visual = prim.body_to_shape;
    switch (prim.type) {
      case lw::CollisionPrimitive::Type::Box:
        v.mesh = 0;
        v.scale = prim.box_size;
        break;
      case lw::CollisionPrimitive::Type::Cylinder:
        v.mesh = 1;
        v.scale = Eigen::Vector3d(prim.radius, prim.radius, prim.length);
        break;
      case lw::CollisionPrimitive::Type::Sphere:
        v.mesh = 2;
        v.scale = Eigen::Vector3d::Constant(prim.radius);
        break;
    }
    g.visuals.push_back(v);
  }
  return g;
}

MeshData simplifiedForDisplay(const MeshData& mesh, float tolerance_m) {
  constexpr std::size_t kStride = 8 * sizeof(float);
  const std::size_t n = mesh.vertexCount();
  if (n == 0 || mesh.indices.size() < 3) return mesh;
  MeshData out = mesh;
  const float scale = meshopt_simplifyScale(mesh.vertices.data(), n, kStride);
  std::vector<std::uint32_t> simplified(mesh.indices.size());
  // meshoptimizer's error is a quadric estimate: on a sphere the surface moved up to 2.6 times
  // the error asked for, so a third of the tolerance is asked for.
  const float target_error = scale > 0 ? tolerance_m / 3 / scale : 0.0f;
  simplified.resize(meshopt_simplify(simplified.data(), mesh.indices.data(), mesh.indices.size(), mesh.vertices.data(), n, kStride, 0,
                                     target_error, 0, nullptr));
  out.indices.resize(simplified.size());
  meshopt_optimizeVertexCache(out.indices.data(), simplified.data(), simplified.size(), n);
  out.vertices.resize(8 * meshopt_optimizeVertexFetch(out.vertices.data(), out.indices.data(), out.indices.size(), mesh.vertices.data(), n, kStride));
  return out;
}

namespace {
struct LoadedFile {
  std::vector<MeshData> meshes;
  std::vector<std::string> texture_paths;  // per mesh, "" for none
};

LoadedFile loadColladaFile(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) throw std::runtime_error("mesh file not found: " + path);
  Assimp::Importer importer;
  // Keep the COLLADA meshes in the URDF's z-up frame (assimp would rotate them to y up).
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  const aiScene* scene = importer.ReadFile(path, aiProcess_Triangulate | aiProcess_GenSmoothNormals |
                                                     aiProcess_JoinIdenticalVertices | aiProcess_PreTransformVertices);
  if (!scene || !scene->HasMeshes()) throw std::runtime_error("cannot read mesh " + path + ": " + importer.GetErrorString());
  LoadedFile out;
  const std::string dir = std::filesystem::path(path).parent_path().string();
  for (unsigned i = 0; i < scene->mNumMeshes; ++i) {
    const aiMesh* mesh = scene->mMeshes[i];
    MeshData m;
    m.vertices.reserve(std::size_t(mesh->mNumVertices) * 8);
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D p = mesh->mVertices[v];
      const aiVector3D n = mesh->HasNormals() ? mesh->mNormals[v] : aiVector3D(0, 0, 1);
      const aiVector3D t = mesh->HasTextureCoords(0) ? mesh->mTextureCoords[0][v] : aiVector3D(0, 0, 0);
      m.vertices.insert(m.vertices.end(), {p.x, p.y, p.z, n.x, n.y, n.z, t.x, t.y});
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f)
      if (mesh->mFaces[f].mNumIndices == 3)
        m.indices.insert(m.indices.end(), {mesh->mFaces[f].mIndices[0], mesh->mFaces[f].mIndices[1], mesh->mFaces[f].mIndices[2]});
    m = simplifiedForDisplay(m, kDisplayToleranceM);
    std::string texture;
    if (mesh->mMaterialIndex < scene->mNumMaterials) {
      const aiMaterial* mat = scene->mMaterials[mesh->mMaterialIndex];
      aiString tex;
      if (mesh->HasTextureCoords(0) && mat->GetTexture(aiTextureType_DIFFUSE, 0, &tex) == AI_SUCCESS) {
        std::filesystem::path t(tex.C_Str());
        std::string candidate = (std::filesystem::path(dir) / t.filename()).string();
        if (!std::filesystem::is_regular_file(candidate))
          candidate = (std::filesystem::path(dir) / (std::filesystem::path(path).stem().string() + ".jpg")).string();
        texture = std::filesystem::is_regular_file(candidate) ? candidate : "";
      }
      aiColor3D diffuse(0.6f, 0.6f, 0.6f);
      if (mat->Get(AI_MATKEY_COLOR_DIFFUSE, diffuse) == AI_SUCCESS) m.colour = Eigen::Vector3f(diffuse.r, diffuse.g, diffuse.b);
    }
    out.texture_paths.push_back(texture);
    out.meshes.push_back(std::move(m));
  }
  return out;
}

TextureData decodeTexture(const std::string& path) {
  // A quarter of the 2048 px source is plenty at 1280 x 720 and decodes about 8x faster.
  cv::Mat bgr = cv::imread(path, cv::IMREAD_REDUCED_COLOR_4);
  if (bgr.empty()) throw std::runtime_error("cannot decode texture " + path);
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  cv::flip(rgb, rgb, 0);
  TextureData t;
  t.width = rgb.cols;
  t.height = rgb.rows;
  t.rgb.assign(rgb.data, rgb.data + std::size_t(rgb.total() * rgb.elemSize()));
  t.source = path;
  return t;
}
}  // namespace

RobotGeometry loadRobotGeometry(const lw::RobotModel& model, int threads) {
  std::vector<std::string> files, absent;
  std::map<std::string, int> file_index;
  // A description may lack some meshes (ANYmal B's base, Go1's trunk in ../shared): those bodies
  // are drawn with their collision primitives, the others with their meshes.
  std::array<bool, kBodies> body_absent{};
  for (const auto& v : model.visuals)
    if (!std::filesystem::is_regular_file(v.mesh_file)) {
      body_absent[std::size_t(v.body)] = true;
      if (std::find(absent.begin(), absent.end(), v.mesh_file) == absent.end()) absent.push_back(v.mesh_file);
    }
  for (const auto& v : model.visuals)
    if (!body_absent[std::size_t(v.body)] && !file_index.count(v.mesh_file)) {
      file_index[v.mesh_file] = int(files.size());
      files.push_back(v.mesh_file);
    }
  if (files.empty()) {
    RobotGeometry g = primitiveGeometry(model);
    g.fallback = true;
    g.notice = absent.empty() ? "the URDF names no visual meshes: showing collision primitives"
                              : "no mesh file of the URDF is present: showing collision primitives";
    return g;
  }
  try {
    std::vector<LoadedFile> loaded(files.size());
    std::vector<std::string> texture_files;
    std::map<std::string, int> texture_index;
    std::vector<TextureData> textures;
    // Load meshes in parallel, then decode every distinct texture once, in parallel.
    auto parallel = [&](std::size_t count, auto fn) {
      std::vector<std::future<void>> jobs;
      const int n = std::max(1, threads);
      for (int t = 0; t < n; ++t)
        jobs.push_back(std::async(std::launch::async, [&, t] {
          for (std::size_t i = std::size_t(t); i < count; i += std::size_t(n)) fn(i);
        }));
      for (auto& j : jobs) j.get();
    };
    parallel(files.size(), [&](std::size_t i) { loaded[i] = loadColladaFile(files[i]); });
    for (const auto& f : loaded)
      for (const auto& t : f.texture_paths)
        if (!t.empty() && !texture_index.count(t)) {
          texture_index[t] = int(texture_files.size());
          texture_files.push_back(t);
        }
    textures.resize(texture_files.size());
    parallel(texture_files.size(), [&](std::size_t i) { textures[i] = decodeTexture(texture_files[i]); });

    RobotGeometry g;
    g.textures = std::move(textures);
    std::vector<std::vector<int>> meshes_of_file(files.size());
    for (std::size_t f = 0; f < files.size(); ++f)
      for (std::size_t m = 0; m < loaded[f].meshes.size(); ++m) {
        MeshData mesh = std::move(loaded[f].meshes[m]);
        const std::string& t = loaded[f].texture_paths[m];
        mesh.texture = t.empty() ? -1 : texture_index[t];
        meshes_of_file[f].push_back(int(g.meshes.size()));
        g.meshes.push_back(std::move(mesh));
      }
    for (const auto& v : model.visuals)
      if (!body_absent[std::size_t(v.body)])
        for (int mesh : meshes_of_file[std::size_t(file_index[v.mesh_file])])
          g.visuals.push_back({mesh, v.body, v.body_to_visual, v.scale});
    if (!absent.empty()) {
      RobotGeometry prims = primitiveGeometry(model);
      const int offset = int(g.meshes.size());
      for (auto& m : prims.meshes) g.meshes.push_back(std::move(m));
      std::string bodies;
      for (const auto& v : prims.visuals)
        if (body_absent[std::size_t(v.body)]) g.visuals.push_back({v.mesh + offset, v.body, v.body_to_visual, v.scale});
      for (int b = 0; b < kBodies; ++b)
        if (body_absent[std::size_t(b)]) bodies += (bodies.empty() ? "" : ", ") + model.body_names[std::size_t(b)];
      g.notice = std::filesystem::path(absent.front()).filename().string() + (absent.size() > 1 ? " and others" : "") + " absent: " + bodies +
                 " drawn as collision primitives";
    }
    return g;
  } catch (const std::exception& e) {
    RobotGeometry g = primitiveGeometry(model);
    g.fallback = true;
    g.notice = std::string("robot meshes unavailable (") + e.what() + "): showing collision primitives";
    return g;
  }
}

}  // namespace lw::render
