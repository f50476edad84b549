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

// Which markup a text goes into (escape_markup).
enum class Markup {
  html,  // HTML text and attribute values: & < > " escaped, everything else as it is
  xml,   // XML 1.0 (SVG): also ' escaped, and control characters other than tab, line feed and
         // carriage return (which XML 1.0 forbids) replaced by '?'
};

// `s` safe to put into `markup` as text or a double-quoted attribute value.
inline std::string escape_markup(const std::string& s, Markup markup) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += markup == Markup::xml ? "&apos;" : "'";
        break;
      default:
        out += markup == Markup::xml && static_cast<unsigned char>(c) < 0x20 && c != '\t' &&
                       c != '\n' && c != '\r'
                   ? '?'
                   : c;
    }
  }
  return out;
}

}  // namespace strider
