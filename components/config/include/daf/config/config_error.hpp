#pragma once
// The error of a wrong configuration file, launch file or command-line
// setting; its message names the file and the key, so a process can log it
// as one line and a CLI print it as is.
#include <stdexcept>

namespace daf::config {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace daf::config
