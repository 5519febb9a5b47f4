#include <clearstep/geometry/atomic_file.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <stdexcept>

namespace clearstep {

void writeFileAtomically(const std::string& path, const std::string& text) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  static thread_local std::mt19937_64 rng(std::random_device{}());
  const fs::path tmp = dir / ("." + target.filename().string() + ".tmp-" + std::to_string(rng()));
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("writeFileAtomically(): cannot create " + tmp.string());
    out << text;
    out.flush();
    if (!out) {
      out.close();
      std::remove(tmp.c_str());
      throw std::runtime_error("writeFileAtomically(): cannot write " + tmp.string());
    }
  }
  std::error_code ec;
  fs::rename(tmp, target, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw std::runtime_error("writeFileAtomically(): cannot replace " + path + ": " + ec.message());
  }
}

}  // namespace clearstep
