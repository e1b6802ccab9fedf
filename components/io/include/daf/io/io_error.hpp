#pragma once
// A file that cannot be read, written or made sense of; the message names it.
#include <stdexcept>

namespace daf::io {

class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace daf::io
