#include "state_file.hpp"

#include <stdexcept>

#include "binary_io.hpp"

namespace vem::bench {

namespace {

constexpr const char* kMagic = "vem-bench-states";
constexpr std::uint64_t kVersion = 1;

}  // namespace

void save_bench_states(const std::string& path, const BenchStates& s) {
  vem::protocol::BinaryWriter w;
  w.text(kMagic);
  w.u64(kVersion);
  w.u64(static_cast<std::uint64_t>(s.scene.structural));
  w.u64(static_cast<std::uint64_t>(s.scene.voids));
  w.f64(s.scene.phi_s);
  w.u64(s.scene.seed);
  w.f64(s.scene.skin);
  w.text(s.prepared_by);
  w.u64(s.states.size());
  for (const auto& [name, st] : s.states) {
    w.text(name);
    w.array(st.position);
    w.array(st.velocity);
    w.array(st.radius);
    w.array(st.species);
  }
  vem::protocol::write_file_atomic(path, w.bytes());
}

BenchStates load_bench_states(const std::string& path) {
  vem::protocol::BinaryReader r(vem::protocol::read_file_bytes(path), path);
  const auto fail = [&path](const std::string& what) { throw std::runtime_error(path + ": " + what); };
  std::string magic;
  try {
    magic = r.text();
  } catch (const std::runtime_error&) {
    fail(std::string("not a bench state file (it does not start with '") + kMagic + "')");
  }
  if (magic != kMagic) fail(std::string("not a bench state file (it does not start with '") + kMagic + "')");
  const std::uint64_t version = r.u64();
  if (version != kVersion)
    fail("bench state file version " + std::to_string(version) + ", expected " + std::to_string(kVersion));
  BenchStates s;
  s.scene.structural = static_cast<std::int64_t>(r.u64());
  s.scene.voids = static_cast<std::int64_t>(r.u64());
  s.scene.phi_s = r.f64();
  s.scene.seed = r.u64();
  s.scene.skin = r.f64();
  s.prepared_by = r.text();
  const std::uint64_t count = r.u64();
  for (std::uint64_t c = 0; c < count; ++c) {
    const std::string name = r.text();
    vem::dem::ParticleState st;
    st.position = r.array<vem::dem::Vec3>();
    st.velocity = r.array<vem::dem::Vec3>();
    st.radius = r.array<double>();
    st.species = r.array<std::uint8_t>();
    const std::size_t n = st.position.size();
    if (st.velocity.size() != n || st.radius.size() != n || st.species.size() != n)
      fail("state '" + name + "': its arrays have unequal lengths (positions " + std::to_string(n) + ")");
    std::size_t structural = 0;
    for (std::uint8_t a : st.species) {
      if (a > 1) fail("state '" + name + "': species " + std::to_string(a) + ", expected 0 (structural) or 1 (void)");
      structural += a == 0;
    }
    if (static_cast<std::int64_t>(structural) != s.scene.structural ||
        static_cast<std::int64_t>(n - structural) != s.scene.voids)
      fail("state '" + name + "': " + std::to_string(structural) + " structural and " +
           std::to_string(n - structural) + " void particles, expected the scene's N_S " +
           std::to_string(s.scene.structural) + " and N_V " + std::to_string(s.scene.voids));
    s.states.emplace(name, std::move(st));
  }
  if (!r.at_end()) fail("bytes after the last state (corrupt file)");
  return s;
}

}  // namespace vem::bench
