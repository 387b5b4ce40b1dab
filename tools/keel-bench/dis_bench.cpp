// DIS benchmarks: Entity State encode and decode (ns per PDU), and the tick cost of
// dead-reckoning 10,000 remote entities (target: under 1 ms per tick on this machine).
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <numbers>

#include "net/dis/entity_table.hpp"
#include "net/dis/pdu.hpp"

namespace {

using namespace keel::net::dis;

EntityState sample(uint16_t entity, uint8_t algorithm) {
  EntityState p;
  p.id = {1, 2, entity};
  p.type = {1, 4, 225, 3, 5, 1, 0};
  p.location_m = {1321681.23 + entity, -4932581.52, 3808464.30};
  p.velocity_mps = {1.5f, -2.25f, 0.1f};
  p.orientation = {0.5f, -0.1f, 0.05f};
  p.dr.algorithm = algorithm;
  p.dr.accel_mps2 = {0.01f, 0.02f, 0.0f};
  p.dr.ang_vel_rps = {0.001f, 0.002f, 0.05f};
  p.marking.set("BENCH");
  return p;
}

void BM_DisEntityStateEncode(benchmark::State& state) {
  EntityState p = sample(1, 4);
  std::array<uint8_t, 256> buf{};
  for (auto _ : state) {
    p.header.timestamp += 2;
    benchmark::DoNotOptimize(encode(p, buf));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_DisEntityStateEncode);

void BM_DisEntityStateDecode(benchmark::State& state) {
  std::array<uint8_t, 256> buf{};
  const size_t n = encode(sample(1, 4), buf);
  EntityState out;
  for (auto _ : state) {
    benchmark::DoNotOptimize(decode(std::span<const uint8_t>(buf.data(), n), out));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_DisEntityStateDecode);

// One tick of the remote entity table: dead-reckon 10,000 entities (and check timeouts).
void BM_DisDeadReckon10kEntitiesPerTick(benchmark::State& state) {
  const uint8_t algorithm = static_cast<uint8_t>(state.range(0));
  const keel::dynamics::NedOrigin origin(36.9 * std::numbers::pi / 180, -75.0 * std::numbers::pi / 180);
  EntityTable table(10'000, 3'600'000'000'000, origin);
  for (uint16_t i = 1; i <= 10'000; ++i) (void)table.update(sample(i, algorithm), 0);
  int64_t t = 0;
  for (auto _ : state) {
    t += 20'000'000;  // 50 Hz
    table.step(t);
    benchmark::DoNotOptimize(table.pos_ecef(0));
  }
  state.counters["entities"] = static_cast<double>(table.size());
}
BENCHMARK(BM_DisDeadReckon10kEntitiesPerTick)->Arg(4)->Arg(8)->Arg(2)->Unit(benchmark::kMicrosecond);

}  // namespace
