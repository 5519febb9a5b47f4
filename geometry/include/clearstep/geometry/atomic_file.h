#pragma once
/** @file Writing output files so that an existing file is never left half-written. */
#include <string>

namespace clearstep {

/** Writes `text` to `path` atomically: a new temporary file "<path>.tmp-<random>" created
 *  exclusively in the same directory, written, fsync'ed, then renamed over the target (and the
 *  directory fsync'ed, best effort). On failure the temporary file is removed and any existing
 *  file at `path` is untouched. Messages start with "<caller>(): <path>: ".
 *  @throws std::runtime_error naming the path and the system error. */
void writeFileAtomically(const std::string& path, const std::string& text,
                         const std::string& caller = "writeFileAtomically");

}  // namespace clearstep
