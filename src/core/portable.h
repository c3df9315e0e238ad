// What Surfcast needs from C++20 beyond what emscripten's libc++ 13 has (the web build, issue 39;
// ../shared/WEB.md): std::bit_cast and std::from_chars for double. On the desktop (libstdc++
// 12) both are the standard ones.
#pragma once

#include <cerrno>
#include <charconv>
#include <cstdlib>
#include <cstring>
#include <string>
#include <system_error>
#include <type_traits>

namespace sc {

template <class To, class From> To bitCast(const From& from) {
  static_assert(sizeof(To) == sizeof(From) && std::is_trivially_copyable_v<From> && std::is_trivially_copyable_v<To>);
  To to;
  std::memcpy(&to, &from, sizeof to);
  return to;
}

// std::from_chars(first, last, value) for a double, general format. Without it: std::strtod on
// a copy, which reads the same decimal numbers to the same double (both round correctly; the
// callers pass only digits, '.', 'e' and signs, and emscripten's C library has no locale to
// change the point).
inline std::from_chars_result parseDouble(const char* first, const char* last, double& value) {
#if defined(__cpp_lib_to_chars) && __cpp_lib_to_chars >= 201611L
  return std::from_chars(first, last, value);
#else
  const std::string text(first, last);
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  const std::ptrdiff_t used = end - text.c_str();
  if (used == 0) return {first, std::errc::invalid_argument};
  if (errno == ERANGE) return {first + used, std::errc::result_out_of_range};
  value = v;
  return {first + used, std::errc()};
#endif
}

} // namespace sc
