#pragma once
// printf-formatted text for the benchmarks' tables, which keep the columns of printf.
#include <cstdarg>
#include <cstdio>
#include <string>

namespace strider::bench {

#if defined(__GNUC__)
__attribute__((format(printf, 1, 2)))
#endif
inline std::string
printf_text(const char* format, ...) {
  va_list args, again;
  va_start(args, format);
  va_copy(again, args);
  const int n = std::vsnprintf(nullptr, 0, format, args);
  va_end(args);
  std::string s(std::size_t(n > 0 ? n : 0), '\0');
  if (n > 0) std::vsnprintf(s.data(), s.size() + 1, format, again);
  va_end(again);
  return s;
}

}  // namespace strider::bench
