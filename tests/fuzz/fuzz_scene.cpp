// libFuzzer target: the scene-file loader answers every input with a scene or a SceneError.
#include "core/scene.h"

#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const sc::Scene s = sc::parseScene(text, "fuzz.toml");
    (void)sc::sceneToToml(s);
  } catch (const sc::SceneError&) {}
  return 0;
}
