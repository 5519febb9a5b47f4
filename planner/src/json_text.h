#pragma once
// Private to clearstep::planner: a JSON value as short text for an error message.
#include <nlohmann/json.hpp>

#include <cstddef>
#include <string>

namespace clearstep::detail {

namespace json_text_detail {

constexpr std::size_t kShortTextLimit = 60;  ///< characters of a message's value text
constexpr int kShortTextDepth = 8;           ///< nesting levels shown, "..." below

template <class Json>
void append(const Json& j, std::string& out, int depth) {
  if (out.size() > kShortTextLimit) return;  // enough text: the rest is cut anyway
  if (!j.is_structured()) {
    out += j.dump(-1, ' ', false, Json::error_handler_t::replace);
    return;
  }
  const bool array = j.is_array();
  out += array ? '[' : '{';
  if (depth >= kShortTextDepth && !j.empty()) {
    out += "...";
  } else {
    bool first = true;
    for (auto it = j.begin(); it != j.end() && out.size() <= kShortTextLimit; ++it) {
      if (!first) out += ',';
      first = false;
      if (!array) out += Json(it.key()).dump(-1, ' ', false, Json::error_handler_t::replace) + ':';
      append(*it, out, depth + 1);
    }
  }
  out += array ? ']' : '}';
}

}  // namespace json_text_detail

/** `j` as compact JSON text (what j.dump() gives), cut to 60 characters with "..." when
 *  longer. Unlike dump(), bounded in depth and length: nlohmann's serializer recurses once per
 *  nesting level, so dumping a deeply nested input ([[[[...]]]] 10000 deep, a bad-input case)
 *  overflowed the stack under AddressSanitizer and would in any build at a larger depth.
 *  Json: nlohmann::json or nlohmann::ordered_json. */
template <class Json>
std::string shortJsonText(const Json& j) {
  std::string s;
  json_text_detail::append(j, s, 0);
  if (s.size() > json_text_detail::kShortTextLimit) s = s.substr(0, 57) + "...";
  return s;
}

}  // namespace clearstep::detail
