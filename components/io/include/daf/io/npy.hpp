#pragma once
// NumPy .npy files (format 1.0, little-endian float32, C order).
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "daf/io/io_error.hpp"

namespace daf::io {

struct NpyArray {
  std::vector<std::size_t> shape;
  std::vector<float> data;  // C order
};

// Writes atomically (temporary file, then rename).
void write_npy(const std::string& path, const NpyArray& array);
// Reads '<f4' arrays in C order; IoError naming the file otherwise.
NpyArray read_npy(const std::string& path);
// The same from the file's bytes; `name` is what errors call it.
NpyArray parse_npy(std::string_view bytes, const std::string& name);

}  // namespace daf::io
