#pragma once
// Whole files written so that a reader never sees half of one: to a
// temporary file beside the target, then renamed into place.
#include <string>

#include "daf/io/io_error.hpp"

namespace daf::io {

// Throws IoError naming `path` when it cannot be written; no partial
// file is left behind.
// The folder it goes in is created first, as for every output of the stack.
void write_file_atomically(const std::string& path, const std::string& bytes);

// Creates the folders `path` goes in (none for a bare file name): an output
// path in a folder that does not exist yet is not an error anywhere.
// Throws IoError naming `path` when they cannot be made.
void make_parent_directories(const std::string& path);

}  // namespace daf::io
