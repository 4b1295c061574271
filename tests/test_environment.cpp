// The suite's environment, the same whether ctest runs a case or a developer runs the
// binary by hand: scratch files under the build folder (suites of different builds never
// share temporary paths), and `generate`'s default CAD database the tiny fixture,
// indexed into a cache of the build folder (the suite neither imports the installed
// catalogs nor writes into the user's cache). Set before any test case runs.
#include <cstdlib>
#include <filesystem>
#include <string>

namespace {

struct SuiteEnvironment {
  SuiteEnvironment() {
    const std::string build = VOXSCENE_BUILD_DIR;
    std::filesystem::create_directories(build + "/test-tmp");
    setenv("TMPDIR", (build + "/test-tmp").c_str(), 1);
    setenv("XDG_CACHE_HOME", (build + "/test-cache").c_str(), 1);
    setenv("VOXSCENE_CAD", VOXSCENE_TEST_DATA "/front_tiny/future", 1);
  }
};

const SuiteEnvironment kSuiteEnvironment;

}  // namespace
