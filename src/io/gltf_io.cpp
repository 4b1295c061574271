#include "voxscene/io/gltf_io.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <sstream>

#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <tiny_gltf.h>

#include "voxscene/error.h"
#include "voxscene/io/atomic_file.h"
#include "voxscene/util/text.h"

namespace voxscene {
namespace fs = std::filesystem;

namespace {

// ---- writing ------------------------------------------------------------------------

// Appends raw bytes to buffer 0 and returns the index of a new view over them.
int addView(tinygltf::Model& model, const void* data, std::size_t bytes, int target) {
  auto& buf = model.buffers[0].data;
  while (buf.size() % 4) buf.push_back(0);
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = buf.size();
  view.byteLength = bytes;
  view.target = target;
  const auto* p = static_cast<const unsigned char*>(data);
  buf.insert(buf.end(), p, p + bytes);
  model.bufferViews.push_back(view);
  return static_cast<int>(model.bufferViews.size()) - 1;
}

int addAccessor(tinygltf::Model& model, int view, int component, int type, std::size_t count,
                std::vector<double> lo = {}, std::vector<double> hi = {}) {
  tinygltf::Accessor a;
  a.bufferView = view;
  a.byteOffset = 0;
  a.componentType = component;
  a.type = type;
  a.count = count;
  a.minValues = std::move(lo);
  a.maxValues = std::move(hi);
  model.accessors.push_back(a);
  return static_cast<int>(model.accessors.size()) - 1;
}

std::vector<glm::vec3> vertexNormals(const Mesh& mesh) {
  std::vector<glm::vec3> n(mesh.vertices.size(), glm::vec3(0.f));
  for (const auto& t : mesh.triangles) {
    // The cross product's length is twice the area: an area-weighted sum.
    const glm::vec3 c = glm::cross(mesh.vertices[t.y] - mesh.vertices[t.x], mesh.vertices[t.z] - mesh.vertices[t.x]);
    n[t.x] += c;
    n[t.y] += c;
    n[t.z] += c;
  }
  for (auto& v : n) {
    const float len = glm::length(v);
    v = len > 0.f && std::isfinite(len) ? v / len : glm::vec3(0.f, 1.f, 0.f);
  }
  return n;
}

int addMesh(tinygltf::Model& model, const GltfNode& node) {
  const Mesh& mesh = node.mesh;
  const int nv = static_cast<int>(mesh.vertices.size());
  glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
  for (const auto& v : mesh.vertices) {
    if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
      throw FormatError("writeGlb: node '" + node.name + "' has a non-finite vertex");
    lo = glm::min(lo, v);
    hi = glm::max(hi, v);
  }
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k)
      if (t[k] < 0 || t[k] >= nv)
        throw FormatError("writeGlb: node '" + node.name + "' has a triangle index out of range");

  // Materials of this mesh become glTF materials [first, first + count).
  const int first_material = static_cast<int>(model.materials.size());
  for (std::size_t i = 0; i < mesh.materials.size(); ++i) {
    const Material& m = mesh.materials[i];
    tinygltf::Material g;
    g.name = m.name;
    g.pbrMetallicRoughness.baseColorFactor = {m.diffuse.r, m.diffuse.g, m.diffuse.b, m.opacity};
    g.pbrMetallicRoughness.metallicFactor = 0.0;
    g.pbrMetallicRoughness.roughnessFactor = 1.0;
    g.alphaMode = m.opacity < 1.f ? "BLEND" : "OPAQUE";
    g.doubleSided = true;
    model.materials.push_back(g);
  }

  const std::vector<glm::vec3> normals = vertexNormals(mesh);
  const int pos_view = addView(model, mesh.vertices.data(), mesh.vertices.size() * sizeof(glm::vec3),
                               TINYGLTF_TARGET_ARRAY_BUFFER);
  const int pos = addAccessor(model, pos_view, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, mesh.vertices.size(),
                              {lo.x, lo.y, lo.z}, {hi.x, hi.y, hi.z});
  const int nrm_view = addView(model, normals.data(), normals.size() * sizeof(glm::vec3), TINYGLTF_TARGET_ARRAY_BUFFER);
  const int nrm = addAccessor(model, nrm_view, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, normals.size());

  // One primitive per material, in order of first use.
  std::vector<int> order;
  std::map<int, std::vector<std::uint32_t>> indices;
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    int m = i < mesh.triangle_material.size() ? mesh.triangle_material[i] : -1;
    if (m >= static_cast<int>(mesh.materials.size())) m = -1;
    auto [it, fresh] = indices.try_emplace(m);
    if (fresh) order.push_back(m);
    const auto& t = mesh.triangles[i];
    it->second.insert(it->second.end(), {std::uint32_t(t.x), std::uint32_t(t.y), std::uint32_t(t.z)});
  }
  tinygltf::Mesh gm;
  gm.name = node.name;
  for (int m : order) {
    const auto& idx = indices[m];
    const int view = addView(model, idx.data(), idx.size() * sizeof(std::uint32_t), TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    tinygltf::Primitive p;
    p.attributes["POSITION"] = pos;
    p.attributes["NORMAL"] = nrm;
    p.indices = addAccessor(model, view, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR, idx.size());
    p.material = m < 0 ? -1 : first_material + m;
    p.mode = TINYGLTF_MODE_TRIANGLES;
    gm.primitives.push_back(p);
  }
  model.meshes.push_back(gm);
  return static_cast<int>(model.meshes.size()) - 1;
}

// ---- reading ------------------------------------------------------------------------

struct Reader {
  const tinygltf::Model& model;
  std::string file;
  std::vector<GltfNode> out;

  // Pointer to element `i` of accessor `a` and the byte stride, bounds-checked.
  const unsigned char* element(int a, std::size_t i, std::size_t elem_bytes) const {
    const auto& acc = model.accessors.at(a);
    const std::string where = file + ": accessors[" + std::to_string(a) + "]";
    if (acc.sparse.isSparse) throw FormatError(where + ": sparse accessors are not supported");
    if (acc.bufferView < 0 || acc.bufferView >= static_cast<int>(model.bufferViews.size()))
      throw FormatError(where + ": no bufferView");
    const auto& view = model.bufferViews[acc.bufferView];
    if (view.buffer < 0 || view.buffer >= static_cast<int>(model.buffers.size()))
      throw FormatError(where + ": bufferView has no buffer");
    const auto& buf = model.buffers[view.buffer].data;
    const std::size_t stride = view.byteStride ? view.byteStride : elem_bytes;
    const std::size_t off = view.byteOffset + acc.byteOffset + i * stride;
    if (off + elem_bytes > buf.size() || acc.byteOffset + i * stride + elem_bytes > view.byteLength)
      throw FormatError(where + ": element " + std::to_string(i) + " lies outside its buffer");
    return buf.data() + off;
  }

  std::vector<glm::vec3> positions(int a) const {
    const auto& acc = model.accessors.at(a);
    if (acc.type != TINYGLTF_TYPE_VEC3 || acc.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT)
      throw FormatError(file + ": accessors[" + std::to_string(a) + "] (POSITION): expected float VEC3");
    std::vector<glm::vec3> v(acc.count);
    for (std::size_t i = 0; i < acc.count; ++i) std::memcpy(&v[i], element(a, i, 12), 12);
    return v;
  }

  std::vector<std::uint32_t> indexList(int a) const {
    const auto& acc = model.accessors.at(a);
    std::size_t bytes = 0;
    switch (acc.componentType) {
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: bytes = 1; break;
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: bytes = 2; break;
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: bytes = 4; break;
      default: throw FormatError(file + ": accessors[" + std::to_string(a) + "] (indices): not an unsigned integer type");
    }
    if (acc.type != TINYGLTF_TYPE_SCALAR)
      throw FormatError(file + ": accessors[" + std::to_string(a) + "] (indices): expected SCALAR");
    std::vector<std::uint32_t> idx(acc.count);
    for (std::size_t i = 0; i < acc.count; ++i) {
      const unsigned char* p = element(a, i, bytes);
      if (bytes == 1) idx[i] = *p;
      else if (bytes == 2) { std::uint16_t s; std::memcpy(&s, p, 2); idx[i] = s; }
      else std::memcpy(&idx[i], p, 4);
    }
    return idx;
  }

  Mesh mesh(int mesh_index) const {
    if (mesh_index < 0 || mesh_index >= static_cast<int>(model.meshes.size()))
      throw FormatError(file + ": node references meshes[" + std::to_string(mesh_index) + "], which does not exist");
    Mesh m;
    std::map<int, int> vertex_offset;  // POSITION accessor -> first vertex in m
    std::map<int, int> material_index; // glTF material -> index into m.materials
    for (const auto& prim : model.meshes[mesh_index].primitives) {
      if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != -1) continue;
      auto pa = prim.attributes.find("POSITION");
      if (pa == prim.attributes.end()) continue;
      auto [vo, fresh] = vertex_offset.try_emplace(pa->second, static_cast<int>(m.vertices.size()));
      std::size_t count = model.accessors.at(pa->second).count;
      if (fresh) {
        const auto v = positions(pa->second);
        m.vertices.insert(m.vertices.end(), v.begin(), v.end());
      }
      int mat = -1;
      if (prim.material >= 0 && prim.material < static_cast<int>(model.materials.size())) {
        auto [mi, new_mat] = material_index.try_emplace(prim.material, static_cast<int>(m.materials.size()));
        if (new_mat) {
          const auto& g = model.materials[prim.material];
          Material mm;
          mm.name = g.name;
          const auto& c = g.pbrMetallicRoughness.baseColorFactor;
          if (c.size() == 4) {
            mm.diffuse = glm::vec3(float(c[0]), float(c[1]), float(c[2]));
            mm.opacity = float(c[3]);
          }
          m.materials.push_back(mm);
        }
        mat = mi->second;
      }
      std::vector<std::uint32_t> idx;
      if (prim.indices >= 0) {
        idx = indexList(prim.indices);
      } else {
        idx.resize(count);
        for (std::size_t i = 0; i < count; ++i) idx[i] = static_cast<std::uint32_t>(i);
      }
      for (std::size_t i = 0; i + 2 < idx.size(); i += 3) {
        for (int k = 0; k < 3; ++k)
          if (idx[i + k] >= count)
            throw FormatError(file + ": meshes[" + std::to_string(mesh_index) + "]: index " +
                              std::to_string(idx[i + k]) + " >= vertex count " + std::to_string(count));
        m.triangles.emplace_back(vo->second + int(idx[i]), vo->second + int(idx[i + 1]), vo->second + int(idx[i + 2]));
        m.triangle_material.push_back(mat);
      }
    }
    return m;
  }

  static glm::mat4 localTransform(const tinygltf::Node& n) {
    if (n.matrix.size() == 16) {
      glm::mat4 m;
      for (int i = 0; i < 16; ++i) glm::value_ptr(m)[i] = float(n.matrix[i]);  // both column-major
      return m;
    }
    glm::mat4 t(1.f), r(1.f), s(1.f);
    if (n.translation.size() == 3)
      t[3] = glm::vec4(float(n.translation[0]), float(n.translation[1]), float(n.translation[2]), 1.f);
    if (n.rotation.size() == 4)
      r = glm::mat4_cast(glm::quat(float(n.rotation[3]), float(n.rotation[0]), float(n.rotation[1]), float(n.rotation[2])));
    if (n.scale.size() == 3) {
      s[0][0] = float(n.scale[0]);
      s[1][1] = float(n.scale[1]);
      s[2][2] = float(n.scale[2]);
    }
    return t * r * s;
  }

  void visit(int index, const glm::mat4& parent, int depth) {
    if (index < 0 || index >= static_cast<int>(model.nodes.size()))
      throw FormatError(file + ": nodes[" + std::to_string(index) + "] does not exist");
    if (depth > 256) throw FormatError(file + ": node hierarchy deeper than 256 (a cycle?)");
    const auto& n = model.nodes[index];
    const glm::mat4 world = parent * localTransform(n);
    if (n.mesh >= 0) out.push_back({n.name.empty() ? "node_" + std::to_string(index) : n.name, mesh(n.mesh), world});
    for (int c : n.children) visit(c, world, depth + 1);
  }
};

// Images are not needed: keep them undecoded (and a missing texture harmless).
bool skipImage(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) {
  return true;
}

}  // namespace

void writeGlb(const fs::path& path, const std::vector<GltfNode>& nodes) {
  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = std::string("voxscene ") + VOXSCENE_VERSION;
  model.buffers.resize(1);
  tinygltf::Scene scene;
  for (const auto& node : nodes) {
    tinygltf::Node n;
    n.name = node.name;
    if (!node.mesh.empty()) n.mesh = addMesh(model, node);
    if (node.transform != glm::mat4(1.f)) {
      const float* p = glm::value_ptr(node.transform);
      n.matrix.assign(p, p + 16);
    }
    model.nodes.push_back(n);
    scene.nodes.push_back(static_cast<int>(model.nodes.size()) - 1);
  }
  model.scenes.push_back(scene);
  model.defaultScene = 0;
  if (model.buffers[0].data.empty()) model.buffers.clear();

  std::ostringstream bytes;
  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToStream(&model, bytes, false, true))
    throw IoError("writeGlb: cannot serialise " + path.string());
  writeFileAtomic(path, bytes.str());
}

std::vector<GltfNode> readGltf(const fs::path& path) {
  if (!fs::is_regular_file(path)) throw IoError("glTF not found: " + path.string());
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(&skipImage, nullptr);
  tinygltf::Model model;
  std::string err, warn;
  const std::string ext = asciiLower(path.extension().string());
  const bool ok = ext == ".glb" ? loader.LoadBinaryFromFile(&model, &err, &warn, path.string())
                                : loader.LoadASCIIFromFile(&model, &err, &warn, path.string());
  if (!ok) throw FormatError(path.string() + ": cannot parse glTF: " + (err.empty() ? warn : err));

  Reader reader{model, path.string(), {}};
  std::vector<int> roots;
  if (!model.scenes.empty()) {
    const int s = model.defaultScene >= 0 && model.defaultScene < static_cast<int>(model.scenes.size()) ? model.defaultScene : 0;
    roots = model.scenes[s].nodes;
  } else {
    std::vector<bool> is_child(model.nodes.size(), false);
    for (const auto& n : model.nodes)
      for (int c : n.children)
        if (c >= 0 && c < static_cast<int>(is_child.size())) is_child[c] = true;
    for (std::size_t i = 0; i < model.nodes.size(); ++i)
      if (!is_child[i]) roots.push_back(static_cast<int>(i));
  }
  for (int r : roots) reader.visit(r, glm::mat4(1.f), 0);
  return std::move(reader.out);
}

}  // namespace voxscene
