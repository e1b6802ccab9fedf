#include "daf/audio/atomic_file.hpp"

#include <unistd.h>

#include <cstdio>
#include <fstream>

#include "daf/audio/wav.hpp"

namespace daf::audio {

void write_file_atomically(const std::string& path, const std::string& bytes) {
  const std::string tmp = path + ".tmp" + std::to_string(getpid());
  {
    std::ofstream f(tmp, std::ios::binary);
    if (!f) throw AudioError(path + ": cannot write (directory missing or not writable)");
    f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!f) {
      f.close();
      std::remove(tmp.c_str());
      throw AudioError(path + ": write failed");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw AudioError(path + ": cannot move the finished file into place");
  }
}

}  // namespace daf::audio
