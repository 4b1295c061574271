#include "voxscene/synth/noise.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "voxscene/error.h"
#include "voxscene/io/json_io.h"
#include "voxscene/util/random.h"

namespace voxscene {

bool NoiseProfile::exact() const {
  return position_sigma == 0.f && height_sigma == 0.f && size_sigma == 0.f && yaw_sigma_deg == 0.f &&
         flip_prob == 0.f && push_prob == 0.f && pull_fraction == 0.f;
}

std::vector<NoiseProfile> loadNoiseProfiles(const std::filesystem::path& path) {
  const std::string file = path.string();
  const Json j = readJsonFile(path);
  if (!j.is_object()) throw ConfigError(file + ": expected a JSON object");
  for (auto it = j.begin(); it != j.end(); ++it)
    if (it.key() != "profiles" && it.key() != "_doc") throw ConfigError(file + ": unknown key '" + it.key() + "'");
  if (!j.contains("profiles") || !j["profiles"].is_array() || j["profiles"].empty())
    throw ConfigError(file + ": profiles: expected a non-empty list");
  std::vector<NoiseProfile> out;
  std::set<std::string> names;
  for (std::size_t i = 0; i < j["profiles"].size(); ++i) {
    const Json& p = j["profiles"][i];
    std::string where = file + ": profiles[" + std::to_string(i) + "]";
    if (!p.is_object() || !p.contains("name") || !p["name"].is_string() || p["name"].get<std::string>().empty())
      throw ConfigError(where + ": expected an object with a non-empty name");
    NoiseProfile np;
    np.name = p["name"].get<std::string>();
    where += " ('" + np.name + "')";
    if (!names.insert(np.name).second) throw ConfigError(where + ": repeated name");
    struct Field {
      const char* key;
      float* value;
      bool probability;
    };
    const Field fields[] = {{"position_sigma", &np.position_sigma, false}, {"height_sigma", &np.height_sigma, false},
                            {"size_sigma", &np.size_sigma, false},         {"yaw_sigma_deg", &np.yaw_sigma_deg, false},
                            {"flip_prob", &np.flip_prob, true},            {"push_prob", &np.push_prob, true},
                            {"push_overlap", &np.push_overlap, true},      {"pull_fraction", &np.pull_fraction, true}};
    for (auto it = p.begin(); it != p.end(); ++it) {
      if (it.key() == "name") continue;
      const Field* f = std::find_if(std::begin(fields), std::end(fields),
                                    [&](const Field& x) { return it.key() == x.key; });
      if (f == std::end(fields)) throw ConfigError(where + ": unknown key '" + it.key() + "'");
      if (!it.value().is_number()) throw ConfigError(where + "." + it.key() + ": expected a number");
      const double v = it.value().get<double>();
      if (!std::isfinite(v) || v < 0 || (f->probability && v > 1))
        throw ConfigError(where + "." + it.key() + ": out of range (" + it.value().dump() + ")");
      *f->value = static_cast<float>(v);
    }
    out.push_back(np);
  }
  return out;
}

namespace {

// Half extent of a box's footprint along the unit direction d (x–z plane).
float supportRadius(const Box& b, const glm::vec2& d) {
  const float c = std::cos(b.angle), s = std::sin(b.angle);
  // Canonical x axis -> (c, -s), canonical z axis -> (s, c) in world (x, z).
  return b.size.x * std::abs(d.x * c - d.y * s) + b.size.z * std::abs(d.x * s + d.y * c);
}

// The variates of one applyNoise call. Profiles with a pull use voxscene's own 53-bit
// uniforms and Box–Muller Gaussians; the older profiles keep libstdc++'s algorithms,
// which made the anchors files that exist (see noise.h). Both are portable
// (util/random.h).
class Variates {
 public:
  Variates(std::uint64_t seed, bool own) : rng_(seed), own_(own) {}
  double uniform() { return own_ ? unitUniform(rng_) : libstdcxx::canonical(rng_); }
  double normal() {
    if (!own_) return std_normal_(rng_);
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = 1.0 - uniform(), u2 = uniform();  // u1 in (0, 1]: log is finite
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2.0 * M_PI * u2);
    has_spare_ = true;
    return r * std::cos(2.0 * M_PI * u2);
  }

 private:
  Rng rng_;
  bool own_;
  libstdcxx::NormalVariate std_normal_;
  bool has_spare_ = false;
  double spare_ = 0;
};

// Each box's x/z displacement towards the centre of its nearest other box (by x/z
// centre distance; the lowest index wins a tie), `fraction` of the way.
std::vector<glm::vec2> pullsOf(const std::vector<Box>& boxes, float fraction) {
  std::vector<glm::vec2> out(boxes.size(), glm::vec2(0.f));
  if (!(fraction > 0.f)) return out;
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const glm::vec2 ci(boxes[i].position.x, boxes[i].position.z);
    float best_d = 1e30f;
    glm::vec2 best(0.f);
    for (std::size_t k = 0; k < boxes.size(); ++k) {
      if (k == i) continue;
      const glm::vec2 ck(boxes[k].position.x, boxes[k].position.z);
      const float d = glm::length(ck - ci);
      if (d < best_d) {
        best_d = d;
        best = ck - ci;
      }
    }
    if (best_d < 1e29f) out[i] = fraction * best;
  }
  return out;
}

}  // namespace

std::vector<Box> applyNoise(const std::vector<Box>& boxes, const NoiseProfile& p, std::uint64_t seed) {
  if (p.exact()) return boxes;
  Variates v(seed, p.pull_fraction > 0.f);
  // The pulls come from the unperturbed boxes, every object at once.
  const std::vector<glm::vec2> pulls = pullsOf(boxes, p.pull_fraction);
  // Draw a fixed number of variates per object so that one object's outcome does not
  // shift the others' streams.
  std::vector<Box> out = boxes;
  for (std::size_t bi = 0; bi < out.size(); ++bi) {
    Box& b = out[bi];
    const double u_flip = v.uniform(), u_dir = v.uniform();
    const double n_yaw = v.normal(), n_sx = v.normal(), n_sy = v.normal(), n_sz = v.normal();
    const double n_px = v.normal(), n_py = v.normal(), n_pz = v.normal();
    if (u_flip < p.flip_prob) {
      if (u_dir < 1.0 / 3.0) {
        b.angle += static_cast<float>(M_PI);
      } else {
        b.angle += static_cast<float>(u_dir < 2.0 / 3.0 ? M_PI_2 : -M_PI_2);
        std::swap(b.size.x, b.size.z);
      }
    }
    b.angle = wrapAngle(b.angle + static_cast<float>(n_yaw * p.yaw_sigma_deg * M_PI / 180.0));
    b.size.x *= static_cast<float>(std::exp(n_sx * p.size_sigma));
    b.size.y *= static_cast<float>(std::exp(n_sy * p.size_sigma));
    b.size.z *= static_cast<float>(std::exp(n_sz * p.size_sigma));
    b.size = glm::max(b.size, glm::vec3(0.005f));
    b.position.x += static_cast<float>(n_px * p.position_sigma);
    b.position.y += static_cast<float>(n_py * p.height_sigma);
    b.position.z += static_cast<float>(n_pz * p.position_sigma);
    b.position.x += pulls[bi].x;
    b.position.z += pulls[bi].y;
  }
  // Pushes, against the already perturbed neighbours.
  for (std::size_t i = 0; i < out.size(); ++i) {
    const double u_push = v.uniform();
    if (!(u_push < p.push_prob) || out.size() < 2) continue;
    std::size_t best = i;
    float best_d = 1e30f;
    for (std::size_t k = 0; k < out.size(); ++k) {
      if (k == i) continue;
      const float d = glm::length(glm::vec2(out[k].position.x - out[i].position.x, out[k].position.z - out[i].position.z));
      if (d < best_d) {
        best_d = d;
        best = k;
      }
    }
    if (best == i || !(best_d > 1e-4f)) continue;
    const glm::vec2 d = glm::vec2(out[best].position.x - out[i].position.x, out[best].position.z - out[i].position.z) / best_d;
    const float ri = supportRadius(out[i], d), rk = supportRadius(out[best], d);
    const float gap = best_d - ri - rk;
    const float move = gap + p.push_overlap * 2.f * ri;
    if (move <= 0.f) continue;  // already overlapping that much
    out[i].position.x += move * d.x;
    out[i].position.z += move * d.y;
  }
  return out;
}

}  // namespace voxscene
