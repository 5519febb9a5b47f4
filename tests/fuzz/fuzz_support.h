#pragma once
// Shared by the libFuzzer targets: bytes to a private temporary file, and the rule that a reader
// may only fail with the exceptions its documentation names (anything else escapes, aborts and
// is reported by libFuzzer as a crash).
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>

namespace clearstep::fuzz {

/** A file in $TMPDIR (or /tmp) private to this process, rewritten on every call. */
inline std::string writeTemp(const std::uint8_t* data, std::size_t size, const std::string& ext) {
  const char* dir = std::getenv("TMPDIR");
  const std::string path =
      std::string(dir && *dir ? dir : "/tmp") + "/clearstep-fuzz-" + std::to_string(getpid()) + ext;
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

/** Runs `f`; input errors (std::invalid_argument, std::runtime_error, std::out_of_range, which
 *  the command line maps to exit code 2) are expected, anything else propagates. */
template <class F>
void expectOnlyInputErrors(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument&) {
  } catch (const std::out_of_range&) {
  } catch (const std::runtime_error&) {
  }
}

}  // namespace clearstep::fuzz
