// The apps' one error for a bad configuration: its message starts "file:line:col: key:".
#pragma once

#include <stdexcept>

namespace softgrip::apps {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace softgrip::apps
