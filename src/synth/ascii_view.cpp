#include <sstream>

#include "synth/synth_detail.h"

// ASCII pictures of synthesized scenes (`voxscene synth --ascii N`), for a look at the
// layouts without a renderer.
namespace voxscene::synth {

// A character map of the plan seen from above, 0.15 m a cell: '#' wall, '.' free, a
// letter for the largest object covering the cell (lower case = its front half), '*' a
// lamp over free floor.
std::string asciiView(const Plan& plan) {
  Aabb b;
  for (const auto& p : plan.floor) b.add(glm::vec3(p.x, 0.f, p.y));
  const float cell = plan.room_type == "shelf" ? 0.03f : 0.15f;
  std::ostringstream o;
  o << plan.house_id << "_" << plan.room_instance << " (" << plan.split << ", " << plan.objects.size()
    << " objects; +x right, +z down):\n";
  std::map<std::string, char> legend;
  for (float z = b.lo.z + cell / 2; z < b.hi.z; z += cell) {
    for (float x = b.lo.x + cell / 2; x < b.hi.x; x += cell) {
      char c = pointInPolygon(plan.floor, {x, z}) ? '.' : '#';
      float best = -1;
      const auto consider = [&](const Placement& p, bool lamp) {
        const glm::vec3 l = p.box.toLocal(glm::vec3(x, p.box.position.y, z));
        if (std::abs(l.x) > p.box.size.x || std::abs(l.z) > p.box.size.z) return;
        if (lamp) {
          if (c == '.') c = '*';
          return;
        }
        if (p.box.volume() <= best) return;
        best = p.box.volume();
        char ch = static_cast<char>(std::toupper(static_cast<unsigned char>(p.cls[0])));
        if (p.cls == "double_bed" || p.cls == "single_bed" || p.cls == "kids_bed") ch = 'B';
        if (p.cls == "nightstand") ch = 'N';
        if (p.cls == "chair" || p.cls == "dining_chair" || p.cls == "lounge_chair") ch = 'H';
        if (l.z > 0) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
        legend[std::string(1, static_cast<char>(std::toupper(static_cast<unsigned char>(ch))))] = ch;
        c = ch;
      };
      for (const auto& p : plan.structure) consider(p, false);
      for (const auto& p : plan.objects) consider(p, p.cls.find("lamp") != std::string::npos);
      o << c;
    }
    o << "\n";
  }
  o << "  objects:";
  for (const auto& p : plan.objects) o << " " << p.cls;
  o << "\n";
  return o.str();
}

// Shelves seen from the front, 0.03 m a cell: '=' boards, '|' sides, a letter an item.
std::string asciiFront(const Plan& plan) {
  std::vector<Aabb> parts;  // the generated shelf is a list of 8-vertex boxes
  for (const auto& [id, mesh] : plan.generated)
    for (std::size_t v = 0; v + 8 <= mesh->vertices.size(); v += 8) {
      Aabb b;
      for (std::size_t k = 0; k < 8; ++k) b.add(mesh->vertices[v + k]);
      parts.push_back(b);
    }
  Aabb all;
  for (const auto& b : parts) all.add(b);
  const float cell = 0.03f;
  std::ostringstream o;
  o << plan.house_id << "_" << plan.room_instance << " (" << plan.split << ", " << plan.objects.size()
    << " items; front view, +x right, +y up):\n";
  for (float y = all.hi.y - cell / 2; y > 0.f; y -= cell) {
    for (float x = all.lo.x + cell / 2; x < all.hi.x; x += cell) {
      char c = ' ';
      for (const auto& b : parts) {
        const glm::vec3 e = b.extent();
        if (e.z < 0.5f * all.extent().z) continue;  // the back panel
        if (x >= b.lo.x && x <= b.hi.x && y + cell / 2 >= b.lo.y && y - cell / 2 <= b.hi.y) c = e.y > e.x ? '|' : '=';
      }
      for (const auto& p : plan.objects) {
        Aabb b;
        for (const auto& corner : p.box.corners()) b.add(corner);
        if (x >= b.lo.x && x <= b.hi.x && y >= b.lo.y && y <= b.hi.y) c = p.cls[0];
      }
      o << c;
    }
    o << "\n";
  }
  o << "  items:";
  for (const auto& p : plan.objects) o << " " << p.cls;
  o << "\n";
  return o.str();
}

}  // namespace voxscene::synth
