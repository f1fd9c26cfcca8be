// SPDX-License-Identifier: MIT
// Bad input in a scene or suite file. what() is `FILE:LINE: key 'x': what is wrong, what is
// expected`; the command line prints it on standard error and exits with status 2.
#pragma once

#include <stdexcept>
#include <string>

namespace jb {

class InputError : public std::runtime_error {
 public:
  InputError(const std::string& file, int line, const std::string& key, const std::string& what)
      : std::runtime_error(file + ":" + std::to_string(line) + ": key '" + key + "': " + what),
        file_(file),
        line_(line),
        key_(key) {}
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& key() const { return key_; }

 private:
  std::string file_;
  int line_;
  std::string key_;
};

}  // namespace jb
