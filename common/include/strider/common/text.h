#pragma once
// Small text helpers shared by the libraries.
#include <string>

namespace strider {

// `s` with the ASCII letters A-Z made lowercase; other bytes (UTF-8 included) as they are.
inline std::string ascii_lowercase(std::string s) {
  for (char& c : s)
    if (c >= 'A' && c <= 'Z') c = char(c - 'A' + 'a');
  return s;
}

}  // namespace strider
