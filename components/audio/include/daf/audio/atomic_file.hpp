#pragma once
// Whole files written so that a reader never sees half of one: to a
// temporary file beside the target, then renamed into place.
#include <string>

namespace daf::audio {

// Throws AudioError naming `path` when it cannot be written; no partial
// file is left behind.
void write_file_atomically(const std::string& path, const std::string& bytes);

}  // namespace daf::audio
