// libFuzzer target: the .jsurf importer answers every input with a scene or a SceneError.
#include "core/jsurf.h"

#include <cstdint>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> unsupported;
  try {
    (void)sc::parseJsurf(text, "fuzz.jsurf", unsupported);
  } catch (const sc::SceneError&) {}
  return 0;
}
