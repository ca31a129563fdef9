// Writing outputs so that a user never finds half a file: write to a temporary file beside the
// target, flush, then rename over it. Throws std::runtime_error with one line on failure.
#pragma once
#include <functional>
#include <ostream>
#include <string>

namespace lw {

void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write, bool binary = true);
// Creates `dir` (and parents); throws with one line if it cannot be created.
void ensureDirectory(const std::string& dir);

}  // namespace lw
