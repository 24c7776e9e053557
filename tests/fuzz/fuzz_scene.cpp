// libFuzzer target for the scene parser: arbitrary bytes -> JSON -> vem::protocol::parse_scene.
// Allowed outcomes: the JSON library refuses the bytes (nlohmann::json::exception), or the parser
// refuses the document (vem::protocol::InputError), or a scene comes out; then its resolved form
// must parse again to the same scene (same hash). Anything else (another exception, a crash, a
// sanitizer report, a hang) is a finding.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <nlohmann/json.hpp>

#include "scene_json.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(data, data + size, nullptr, true, /*ignore_comments=*/false);
  } catch (const nlohmann::json::exception&) {
    return 0;
  }
  vem::protocol::ParsedScene parsed;
  try {
    parsed = vem::protocol::parse_scene(doc, "fuzz.json");
  } catch (const vem::protocol::InputError&) {
    return 0;
  }
  // A scene: its derived values are finite, and its resolved form round-trips.
  const auto& s = parsed.scene;
  if (!(s.box_edge() > 0) || !(s.t0() > 0) || !(s.increment() > 0)) {
    std::fprintf(stderr, "accepted scene with a non-positive derived value\n");
    std::abort();
  }
  const std::string h = vem::protocol::scene_hash(s);
  try {
    const auto again = vem::protocol::parse_scene(vem::protocol::scene_to_json(s), "resolved.json");
    if (vem::protocol::scene_hash(again.scene) != h) {
      std::fprintf(stderr, "resolved scene parses to another scene\n");
      std::abort();
    }
  } catch (const vem::protocol::InputError& e) {
    std::fprintf(stderr, "resolved scene refused: %s\n", e.what());
    std::abort();
  }
  return 0;
}
