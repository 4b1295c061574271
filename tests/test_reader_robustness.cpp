// Inputs that crashed, hung or allocated without bound in the reader fuzz targets
// (fuzz/, scripts/fuzz.sh): found by the fuzzer, or crafted and run through a target
// where they lie past what mutating 4 KB inputs reaches. Reduced to what makes them
// fail; each reader must refuse them with a voxscene::Error naming the file and field.
#include <catch2/catch.hpp>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "test_scratch.h"
#include "test_zip.h"
#include "voxscene/error.h"
#include "voxscene/io/upstream_anchors.h"

using namespace voxscene;
namespace fs = std::filesystem;

namespace {

std::string readBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void writeBytes(const fs::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary | std::ios::trunc) << bytes;
}

// Sets the uncompressed size that the zip's central directory gives for `entry`.
void patchCentralDirectorySize(std::string& zip, const std::string& entry, std::uint32_t size) {
  for (std::size_t at = zip.find("PK\x01\x02"); at != std::string::npos; at = zip.find("PK\x01\x02", at + 4)) {
    std::uint16_t name_len = 0;
    std::memcpy(&name_len, zip.data() + at + 28, 2);
    if (zip.compare(at + 46, name_len, entry) == 0) {
      std::memcpy(zip.data() + at + 24, &size, 4);
      return;
    }
  }
  FAIL("no central directory record for " << entry);
}

}  // namespace

TEST_CASE("fuzz: an .npz entry claiming 1.5 GB in a tiny file is refused before allocating", "[anchors][io]") {
  // fuzz_npz: one byte changed in the central directory made readNpz allocate 1.6 GB.
  ScratchDir dir("robust_npz_size");
  const fs::path npz = dir.path / "boxes.npz";
  testzip::writeZip(npz, {{"translations.npy", std::string(200, 'x')}});
  std::string bytes = readBytes(npz);
  patchCentralDirectorySize(bytes, "translations.npy", 1500000000u);
  writeBytes(npz, bytes);
  CHECK_THROWS_AS(readUpstreamAnchors(npz, AnchorFormat::kAtiss), FormatError);
  CHECK_THROWS_WITH(readUpstreamAnchors(npz, AnchorFormat::kAtiss),
                    Catch::Contains("boxes.npz:translations.npy") && Catch::Contains("claims 1500000000 bytes"));
}
