#pragma once
/** @file Writing output files so that an existing file is never left half-written. */
#include <string>

namespace clearstep {

/** Writes `text` to `path` atomically: a temporary file in the same directory, flushed, then
 *  renamed over the target. On failure the temporary file is removed and any existing file at
 *  `path` is untouched. @throws std::runtime_error naming the path. */
void writeFileAtomically(const std::string& path, const std::string& text);

}  // namespace clearstep
