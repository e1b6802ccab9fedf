#include "daf/io/npy.hpp"

#include "daf/io/atomic_file.hpp"

#include <cstring>
#include <fstream>
#include <sstream>

namespace daf::io {

void write_npy(const std::string& path, const NpyArray& a) {
  std::size_t count = 1;
  std::string shape = "(";
  for (const auto d : a.shape) {
    count *= d;
    shape += std::to_string(d) + ",";
  }
  if (a.shape.size() > 1) shape.pop_back();
  shape += ")";
  if (count != a.data.size()) throw IoError(path + ": array shape does not match its data size");
  std::string header = "{'descr': '<f4', 'fortran_order': False, 'shape': " + shape + ", }";
  // Magic (6) + version (2) + length (2) + header + newline, padded to 64 bytes.
  const std::size_t total = 10 + header.size() + 1;
  header.append((64 - total % 64) % 64, ' ');
  header += '\n';
  std::string out = "\x93NUMPY";
  out += '\x01';
  out += '\x00';
  const auto len = static_cast<std::uint16_t>(header.size());
  out.append(reinterpret_cast<const char*>(&len), 2);
  out += header;
  out.append(reinterpret_cast<const char*>(a.data.data()), a.data.size() * sizeof(float));
  write_file_atomically(path, out);
}

NpyArray read_npy(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path + ": cannot open");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_npy(ss.str(), path);
}

namespace {

// The dimensions of the header's "'shape': (d0, d1, ...)" entry.
std::vector<std::size_t> parse_shape(std::string_view header, const std::string& path) {
  const auto key = header.find("'shape'");
  const auto open = key == std::string_view::npos ? key : header.find('(', key);
  const auto close = open == std::string_view::npos ? open : header.find(')', open);
  if (close == std::string_view::npos) throw IoError(path + ": the header has no 'shape': (...) entry");
  std::vector<std::size_t> shape;
  std::size_t at = open + 1;
  while (at < close) {
    while (at < close && (header[at] == ' ' || header[at] == ',')) ++at;
    if (at == close) break;
    std::size_t d = 0, digits = 0;
    for (; at < close && header[at] >= '0' && header[at] <= '9'; ++at, ++digits) {
      if (digits == 12) throw IoError(path + ": a dimension of the shape is too large");
      d = d * 10 + static_cast<std::size_t>(header[at] - '0');
    }
    if (digits == 0) throw IoError(path + ": the shape holds something other than non-negative integers");
    shape.push_back(d);
  }
  return shape;
}

}  // namespace

NpyArray parse_npy(std::string_view b, const std::string& path) {
  if (b.size() < 10 || b.compare(0, 6, "\x93NUMPY") != 0) throw IoError(path + ": not a .npy file");
  const int major = static_cast<unsigned char>(b[6]);
  std::size_t hlen = 0, start = 0;
  if (major == 1) {
    hlen = static_cast<unsigned char>(b[8]) | (static_cast<std::size_t>(static_cast<unsigned char>(b[9])) << 8);
    start = 10;
  } else {
    if (b.size() < 12) throw IoError(path + ": truncated header");
    std::uint32_t l;
    std::memcpy(&l, b.data() + 8, 4);
    hlen = l;
    start = 12;
  }
  if (hlen > b.size() - start) throw IoError(path + ": truncated header");
  const std::string_view header = b.substr(start, hlen);
  if (header.find("'<f4'") == std::string_view::npos) throw IoError(path + ": only little-endian float32 ('<f4') is read");
  if (header.find("'fortran_order': False") == std::string_view::npos) throw IoError(path + ": only C order is read");
  NpyArray a;
  a.shape = parse_shape(header, path);
  const std::size_t body = start + hlen, floats = (b.size() - body) / sizeof(float);
  std::size_t count = 1;
  for (const auto d : a.shape) {
    if (d != 0 && count > floats / d) throw IoError(path + ": data size does not match the shape");  // and no overflow
    count *= d;
  }
  if (b.size() - body != count * sizeof(float)) throw IoError(path + ": data size does not match the shape");
  a.data.resize(count);
  if (count) std::memcpy(a.data.data(), b.data() + body, count * sizeof(float));
  return a;
}

}  // namespace daf::io
