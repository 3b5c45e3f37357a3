// The JSON scene reader (it also validates and prepares the world: neighbours, timestep, forces).
#include "dem/engine/scene.hpp"
#include "fuzz/harnesses.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 20000) return 0;  // a scene of a few particles says all a reader can get wrong
  return gbmlab::fuzz::guarded(data, size, [](const std::string& text) { (void)gbmlab::dem::parse_scene(text, "fuzz.json"); });
}
