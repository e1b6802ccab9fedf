#pragma once
// Typed errors of the runtime. Each message names the input and what is wrong,
// so a process can log it as one line and a CLI can print it as is.
#include <stdexcept>
#include <string>

namespace daf::runtime {

// A configuration file, launch file or command-line setting is wrong.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A DDS entity could not be created or used.
class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace daf::runtime
