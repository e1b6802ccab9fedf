#include "daf/audio/npy.hpp"

#include "daf/audio/atomic_file.hpp"

#include <cstring>
#include <fstream>
#include <sstream>

namespace daf::audio {

void write_npy(const std::string& path, const NpyArray& a) {
  std::size_t count = 1;
  std::string shape = "(";
  for (const auto d : a.shape) {
    count *= d;
    shape += std::to_string(d) + ",";
  }
  if (a.shape.size() > 1) shape.pop_back();
  shape += ")";
  if (count != a.data.size()) throw AudioError(path + ": array shape does not match its data size");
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
  if (!in) throw AudioError(path + ": cannot open");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string b = ss.str();
  if (b.size() < 10 || b.compare(0, 6, "\x93NUMPY") != 0) throw AudioError(path + ": not a .npy file");
  const int major = static_cast<unsigned char>(b[6]);
  std::size_t hlen = 0, start = 0;
  if (major == 1) {
    hlen = static_cast<unsigned char>(b[8]) | (static_cast<std::size_t>(static_cast<unsigned char>(b[9])) << 8);
    start = 10;
  } else {
    if (b.size() < 12) throw AudioError(path + ": truncated header");
    std::uint32_t l;
    std::memcpy(&l, b.data() + 8, 4);
    hlen = l;
    start = 12;
  }
  if (start + hlen > b.size()) throw AudioError(path + ": truncated header");
  const std::string header = b.substr(start, hlen);
  if (header.find("'<f4'") == std::string::npos) throw AudioError(path + ": only little-endian float32 ('<f4') is read");
  if (header.find("'fortran_order': False") == std::string::npos) throw AudioError(path + ": only C order is read");
  NpyArray a;
  const auto open = header.find('(', header.find("'shape'")), close = header.find(')', open);
  std::stringstream dims(header.substr(open + 1, close - open - 1));
  std::size_t count = 1;
  for (std::string d; std::getline(dims, d, ',');) {
    if (d.find_first_not_of(' ') == std::string::npos) continue;
    a.shape.push_back(std::stoul(d));
    count *= a.shape.back();
  }
  const std::size_t body = start + hlen;
  if (b.size() - body != count * sizeof(float)) throw AudioError(path + ": data size does not match the shape");
  a.data.resize(count);
  std::memcpy(a.data.data(), b.data() + body, count * sizeof(float));
  return a;
}

}  // namespace daf::audio
