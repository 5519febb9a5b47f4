#pragma once
// Small helpers shared by the geometry tests: scratch directories, files, model paths.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

namespace clearstep::test {

/** A fresh directory under the system temp dir, removed when the object dies. */
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& tag) {
    static std::mt19937_64 rng(std::random_device{}());
    path_ =
        std::filesystem::temp_directory_path() / ("clearstep-" + tag + "-" + std::to_string(rng()));
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

inline void writeFile(const std::string& path, const std::string& text) {
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  std::ofstream out(path, std::ios::binary);
  out << text;
}

inline std::string hrp2Urdf() { return std::string(CLEARSTEP_MESHES_DIR) + "/hrp2/hrp2.urdf"; }
inline std::string hrp2Profile() {
  return std::string(CLEARSTEP_MESHES_DIR) + "/hrp2/hrp2_profile.json";
}
inline std::string hrp4cDir() {
  return std::string(CLEARSTEP_SHARED_MODELS_DIR) + "/hrp4c_description";
}

/** Skips the test, visibly, when the third-party models folder is absent (a user's machine).
 *  With CLEARSTEP_REQUIRE_SHARED_MODELS=1 in the environment (set by .ci/run) it fails instead,
 *  so CI cannot pass by skipping. */
#define CLEARSTEP_REQUIRE_SHARED_MODELS()                                                          \
  do {                                                                                             \
    if (!std::filesystem::is_directory(::clearstep::test::hrp4cDir())) {                           \
      const char* required = std::getenv("CLEARSTEP_REQUIRE_SHARED_MODELS");                       \
      if (required && std::string(required) == "1")                                                \
        FAIL() << "third-party models required but not found at "                                  \
               << ::clearstep::test::hrp4cDir();                                                   \
      GTEST_SKIP() << "SKIPPED: third-party models not found at " << ::clearstep::test::hrp4cDir() \
                   << " (they are present in CI)";                                                 \
    }                                                                                              \
  } while (0)

}  // namespace clearstep::test
