// Microbenchmarks (Google Benchmark) of the engine's kernels on a random overlapping packing:
// force kernel, neighbour build, integrator, the paper's CN observable, and a whole step, with N
// from 1e3 to 1e6 (the scaling of one step's cost must be linear). Run by hand:
//   ./build/vem_microbench --benchmark_out=results/bench/micro.json --benchmark_out_format=json
#include <benchmark/benchmark.h>

#include <cmath>
#include <string>
#include <vector>

#include "dem/contact_scales.hpp"
#include "dem/force_kernel.hpp"
#include "dem/integrator.hpp"
#include "dem/observables.hpp"
#include "dem/rng.hpp"
#include "dem/spatial_order.hpp"
#include "dem/system.hpp"

namespace {

using namespace vem::dem;

// N spheres of two species (2:1, radii 1 and 0.8) at Phi ~ 0.55, positions uniform: random
// overlaps of a few per cent, about six contacts per particle, like a compressed VEM state.
// Listed in Morton order unless `morton` is false.
System make_system(std::size_t n, bool morton = true, DampingKind damping = DampingKind::local) {
  const double r1 = 1.0, r2 = 0.8;
  const double n1 = std::floor(n * 2.0 / 3.0), n2 = static_cast<double>(n) - n1;
  const double volume = 4.0 / 3.0 * 3.14159265358979 * (n1 * r1 * r1 * r1 + n2 * r2 * r2 * r2) / 0.55;
  EngineConfig cfg;
  cfg.species = {{"S", 1000.0, 1e3, 1e-2, 0.0}, {"V", 100.0, 1e2, 1e-2, 0.0}};
  cfg.box = PeriodicBox::cube(std::cbrt(volume));
  cfg.skin = 0.1;
  cfg.damping = {damping, 0.7, 1.0, {}};
  cfg.inertia = {InertiaKind::floor, 1.0, 0};
  ParticleState s;
  Random rng(7);
  const double l = cfg.box.edges().x;
  for (std::size_t i = 0; i < n; ++i) {
    s.position.push_back({rng.uniform() * l, rng.uniform() * l, rng.uniform() * l});
    const bool big = static_cast<double>(i) < n1;
    s.radius.push_back(big ? r1 : r2);
    s.species.push_back(big ? 0 : 1);
  }
  if (morton) {  // as the protocol orders its placement
    const auto order = morton_order(s.position, cfg.box);
    apply_order(s.position, order);
    apply_order(s.radius, order);
    apply_order(s.species, order);
  }
  System sys(cfg, std::move(s));
  sys.advance(1);
  return sys;
}

void BM_Step(benchmark::State& state) {
  System sys = make_system(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) sys.advance(1);
  state.SetItemsProcessed(state.iterations() * state.range(0));
  state.counters["list_entries_per_particle"] =
      static_cast<double>(sys.neighbors().entries()) / static_cast<double>(state.range(0));
}

ListKind list_kind(long long arg) { return arg != 0 ? ListKind::half : ListKind::full; }

// range(1): 1 for particles in Morton order (as the protocol places them), 0 for random order.
// range(2): 1 for a half list (the engine's frictionless path), 0 for a full list.
void BM_ForceKernel(benchmark::State& state) {
  System sys = make_system(static_cast<std::size_t>(state.range(0)), state.range(1) != 0);
  ParticleState st = sys.state();
  NeighborList list(sys.config().skin, list_kind(state.range(2)));
  list.build(st, sys.box());
  StepContext ctx{st, sys.box(), sys.pairs(), list, sys.dt()};
  for (auto _ : state) {
    compute_forces(ctx, NoShear{});
    benchmark::DoNotOptimize(st.force.data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}

// range(1) as BM_ForceKernel's range(2).
void BM_NeighborBuild(benchmark::State& state) {
  System sys = make_system(static_cast<std::size_t>(state.range(0)));
  NeighborList list(sys.config().skin, list_kind(state.range(1)));
  for (auto _ : state) {
    list.build(sys.state(), sys.box());
    benchmark::DoNotOptimize(list.indices().data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}

// range(1) (BM_IntegratorEnergy): 1 with the kinetic energy (the stepper's checked steps), 0
// without (the others); BM_Integrator is the former.
template <bool kEnergy>
void integrator(benchmark::State& state) {
  System sys = make_system(static_cast<std::size_t>(state.range(0)));
  ParticleState st = sys.state();
  NeighborList list(sys.config().skin);
  StepContext ctx{st, sys.box(), sys.pairs(), list, sys.dt()};
  list.build(st, sys.box());
  // The forces stay those of the first step, so the velocities drift from iteration to
  // iteration; the update's work per particle does not depend on their values (no subnormals
  // arise while they grow).
  std::vector<StepSums> scratch;
  const LocalDamping damping{0.7};
  for (auto _ : state) benchmark::DoNotOptimize(integrate<kEnergy>(ctx, damping, scratch));
  state.SetItemsProcessed(state.iterations() * state.range(0));
}

void BM_Integrator(benchmark::State& state) { integrator<true>(state); }
void BM_IntegratorEnergy(benchmark::State& state) {
  if (state.range(1) != 0) integrator<true>(state);
  else integrator<false>(state);
}

void BM_CoordinationNumber(benchmark::State& state) {
  System sys = make_system(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state)
    benchmark::DoNotOptimize(coordination_number(sys.state().position, sys.state().species, sys.box(), 0, 2.02));
  state.SetItemsProcessed(state.iterations() * state.range(0));
}

// The force pass's divider loop (contact_scales.hpp) over one buffer of 256 contacts at each
// vector width (range 0: 0 scalar, 1 SSE2, 2 AVX2, 3 AVX-512), in cache: what one contact's
// square root and division cost at each. A width this CPU does not run is skipped.
void BM_ContactScales(benchmark::State& state) {
  const auto width = static_cast<VectorWidth>(state.range(0));
  if (!runs_here(width)) {
    state.SkipWithError("this CPU does not run that width");
    return;
  }
  constexpr std::size_t kCount = 256;
  std::vector<double> r2(kCount), reach(kCount), k_n(kCount), scale(kCount);
  Random rng(5);
  for (std::size_t m = 0; m < kCount; ++m) {
    reach[m] = 1.0 + rng.uniform();
    const double r = reach[m] * (1.0 - 0.01 * rng.uniform());
    r2[m] = r * r;
    k_n[m] = 1e3 * (1.0 + rng.uniform());
  }
  for (auto _ : state) {
    contact_scales(width, r2.data(), reach.data(), k_n.data(), scale.data(), kCount);
    benchmark::DoNotOptimize(scale.data());
    benchmark::ClobberMemory();
  }
  state.SetLabel(std::string(to_string(width)));
  state.SetItemsProcessed(state.iterations() * static_cast<long long>(kCount));
}

}  // namespace

// Arithmetic only, no memory: eight independent square-root chains keep the divider busy, as
// the force kernel does. Run on 1 and 2 threads at once: if the machine's two hardware threads
// are two cores, the rate summed over threads doubles; if they share a core's divider it does
// not, and no kernel of this kind can scale past what this one does.
void BM_DividerOnEveryThread(benchmark::State& state) {
  double x[8] = {1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0};
  for (auto _ : state) {
    for (int k = 0; k < 1000; ++k)
      for (double& v : x) v = std::sqrt(v + 1.0);
    benchmark::DoNotOptimize(x);
  }
  state.SetItemsProcessed(state.iterations() * 8000);
}

BENCHMARK(BM_DividerOnEveryThread)->Threads(1)->Threads(2)->UseRealTime();
BENCHMARK(BM_ContactScales)->DenseRange(0, 3);
BENCHMARK(BM_Step)->RangeMultiplier(10)->Range(1000, 1000000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ForceKernel)->ArgsProduct({{1000, 10000, 100000, 1000000}, {0, 1}, {0, 1}})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_NeighborBuild)->ArgsProduct({{1000, 10000, 100000, 1000000}, {0, 1}})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Integrator)->RangeMultiplier(10)->Range(1000, 1000000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_IntegratorEnergy)->ArgsProduct({{10000, 100000}, {0, 1}})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CoordinationNumber)->RangeMultiplier(10)->Range(1000, 1000000)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
