#pragma once
// Typed errors of the runtime. Each message names the input and what is wrong,
// so a process can log it as one line and a CLI can print it as is.
#include <stdexcept>
#include <string>

#include "daf/config/config_error.hpp"

namespace daf::runtime {

// A component refuses its configuration with the config library's error.
using config::ConfigError;

// A DDS entity could not be created or used.
class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace daf::runtime
