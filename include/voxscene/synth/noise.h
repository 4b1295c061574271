// Upstream-like noisy anchors: seeded perturbations of ground-truth boxes that
// imitate what layout planners hand to `generate` — position jitter, size error, yaw
// error including 90° / 180° flips, objects pushed into each other, and objects pulled
// towards their nearest neighbour (crowded rooms). The profiles and the meaning of each
// parameter are in configs/noise_profiles.json.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "voxscene/geometry/box.h"

namespace voxscene {

struct NoiseProfile {
  std::string name;
  float position_sigma = 0.f;  // metres, x and z, Gaussian
  float height_sigma = 0.f;    // metres, y, Gaussian
  float size_sigma = 0.f;      // log-normal factor per axis: size *= exp(N(0, size_sigma))
  float yaw_sigma_deg = 0.f;   // degrees, Gaussian
  float flip_prob = 0.f;       // chance of a ±90° or 180° flip (a ±90° one swaps x/z sizes)
  float push_prob = 0.f;       // chance of being pushed into the nearest other object
  float push_overlap = 0.f;    // overlap after a push, share of the object's extent
  // Share of the way each x/z centre moves towards the centre of its nearest other
  // object (nearest by x/z centre distance on the unperturbed boxes; all objects move
  // at once; y untouched). In [0, 1].
  float pull_fraction = 0.f;

  // True when the profile changes nothing.
  bool exact() const;
};

// Reads `{"profiles": [{name, position_sigma, ...}, ...]}` (a "_doc" string is allowed).
// Throws IoError / FormatError, and ConfigError naming the file, profile and key for
// unknown keys, negative values, probabilities outside [0, 1] and repeated names.
std::vector<NoiseProfile> loadNoiseProfiles(const std::filesystem::path& path);

// The noisy copy of `boxes` (room frame). Deterministic in (boxes, profile, seed);
// an exact profile returns `boxes` unchanged. Categories are kept. The same on every
// platform (util/random.h): profiles with a pull (pull_fraction > 0) draw voxscene's own
// uniforms and Box–Muller Gaussians; the older profiles draw libstdc++'s uniform and
// normal algorithms, written out, so the anchors files already made from them stay the
// same.
std::vector<Box> applyNoise(const std::vector<Box>& boxes, const NoiseProfile& profile, std::uint64_t seed);

}  // namespace voxscene
