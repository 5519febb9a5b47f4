#pragma once
// Private helper: numbers in error messages, in their shortest round-trip decimal form.
#include <charconv>
#include <cmath>
#include <string>

namespace clearstep::detail {

/** The shortest decimal text that reads back as `v` ("0.05", "1e-300", "nan", "inf"). */
inline std::string num(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), v);
  return std::string(buffer, result.ptr);
}

}  // namespace clearstep::detail
