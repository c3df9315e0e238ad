// Numbers as text that reads back to the same double: 17 significant digits (formula text,
// scene files, .jsurf files, exported scenes).
#pragma once

#include <cstdio>
#include <string>

namespace sc {

inline std::string exactDecimal(double v) {
  char text[40];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

} // namespace sc
