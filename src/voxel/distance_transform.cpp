#include "voxscene/voxel/distance_transform.h"

#include <algorithm>
#include <limits>

#include "voxscene/error.h"

namespace voxscene {
namespace {

constexpr std::uint32_t kInf = kNoSiteDistance;

// One 1-D pass over n samples with stride: lower envelope of the parabolas
// (q - v)^2 + f(v) of the finite sites. Integer inputs give integer outputs.
void distance1d(std::uint32_t* f, int n, std::size_t stride, std::vector<int>& v, std::vector<double>& z,
                std::vector<std::uint32_t>& tmp) {
  int k = -1;
  for (int q = 0; q < n; ++q) {
    const std::uint32_t fq = f[q * stride];
    if (fq == kInf) continue;
    const double hq = static_cast<double>(fq) + static_cast<double>(q) * q;
    double s = -std::numeric_limits<double>::infinity();
    while (k >= 0) {
      const int p = v[k];
      const double hp = static_cast<double>(f[p * stride]) + static_cast<double>(p) * p;
      s = (hq - hp) / (2.0 * (q - p));
      if (s > z[k]) break;
      --k;
    }
    ++k;
    v[k] = q;
    z[k] = k == 0 ? -std::numeric_limits<double>::infinity() : s;
  }
  if (k < 0) return;  // no site on this line: stays infinite
  const int last = k;
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (k < last && z[k + 1] < q) ++k;
    const std::int64_t d = q - v[k];
    tmp[q] = static_cast<std::uint32_t>(d * d + f[v[k] * stride]);
  }
  for (int q = 0; q < n; ++q) f[q * stride] = tmp[q];
}

}  // namespace

std::vector<std::uint32_t> squaredDistanceTransform(const std::vector<std::uint8_t>& occ, int nx, int ny, int nz) {
  VOX_CHECK_EQ(occ.size(), static_cast<std::size_t>(nx) * ny * nz);
  std::vector<std::uint32_t> d(occ.size());
  const int n = std::max(nx, std::max(ny, nz));
  std::vector<int> v(n);
  std::vector<double> z(n + 1);
  std::vector<std::uint32_t> tmp(n);
  const std::size_t sy = nx, sz = static_cast<std::size_t>(nx) * ny;
  // X: on a binary input the 1-D transform is two sweeps (distance to the last site on
  // either side), squared.
  for (std::size_t line = 0; line < static_cast<std::size_t>(ny) * nz; ++line) {
    const std::uint8_t* o = &occ[line * nx];
    std::uint32_t* out = &d[line * nx];
    int last = -1;
    for (int x = 0; x < nx; ++x) {
      if (o[x]) last = x;
      tmp[x] = last < 0 ? kInf : static_cast<std::uint32_t>(x - last);
    }
    last = -1;
    for (int x = nx - 1; x >= 0; --x) {
      if (o[x]) last = x;
      const std::uint32_t b = last < 0 ? kInf : static_cast<std::uint32_t>(last - x);
      const std::uint32_t m = std::min(tmp[x], b);
      out[x] = m == kInf ? kInf : m * m;
    }
  }
  for (int zz = 0; zz < nz; ++zz)
    for (int x = 0; x < nx; ++x) distance1d(&d[zz * sz + x], ny, sy, v, z, tmp);
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x) distance1d(&d[y * sy + x], nz, sz, v, z, tmp);
  return d;
}

}  // namespace voxscene
