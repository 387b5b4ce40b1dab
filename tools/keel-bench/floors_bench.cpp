// Floors for make bench (tools/bench/results.py): the least work each Keel figure could
// cost, measured in the same run, so every figure is a ratio to something real.
//   BM_FloorByteSwapCopy144     an Entity State's 144 bytes copied with every 16/32/64-bit
//                               field byte-swapped (the wire is big-endian): the floor of
//                               encode and decode
//   BM_FloorModelArithmetic     the SSN model's four force evaluations and M^-1 products of
//                               one RK4 step, without the integrator: the floor of a step
//   BM_FloorPlainLoop10k        10,000 positions advanced by velocity and acceleration over
//                               plain arrays: the floor of dead reckoning 10,000 entities
//   BM_FloorAesCmac16           one AES-128-CMAC (OpenSSL) of a console frame's 16 MAC input
//                               bytes: the floor of authenticated CAN ingest per frame
#include <benchmark/benchmark.h>

#include <array>
#include <cstring>
#include <string>
#include <vector>

#include "app/vehicle_setup.hpp"
#include "dynamics/model.hpp"
#include "kernel/crew/mac.hpp"

namespace {

void BM_FloorByteSwapCopy144(benchmark::State& state) {
  std::array<uint8_t, 144> src{}, dst{};
  for (size_t i = 0; i < src.size(); ++i) src[i] = static_cast<uint8_t>(i * 7 + 1);
  for (auto _ : state) {
    // The Entity State layout: 12-byte header of 16/32-bit fields, then 64-bit positions,
    // 32-bit velocities and angles, a 32-bit appearance, 16-bit ids: the 144 bytes
    // swapped in the widths the fields have (here: nine 64-bit, fourteen 32-bit, eight 16-bit).
    size_t at = 0;
    for (int k = 0; k < 9; ++k, at += 8) {
      uint64_t v;
      std::memcpy(&v, src.data() + at, 8);
      v = __builtin_bswap64(v);
      std::memcpy(dst.data() + at, &v, 8);
    }
    for (int k = 0; k < 14; ++k, at += 4) {
      uint32_t v;
      std::memcpy(&v, src.data() + at, 4);
      v = __builtin_bswap32(v);
      std::memcpy(dst.data() + at, &v, 4);
    }
    for (int k = 0; k < 8; ++k, at += 2) {
      uint16_t v;
      std::memcpy(&v, src.data() + at, 2);
      v = __builtin_bswap16(v);
      std::memcpy(dst.data() + at, &v, 2);
    }
    benchmark::DoNotOptimize(dst.data());
    benchmark::ClobberMemory();
    src[0] = static_cast<uint8_t>(src[0] + 1);
  }
}
BENCHMARK(BM_FloorByteSwapCopy144);

void BM_FloorModelArithmetic(benchmark::State& state) {
  keel::config::FileBundle files;
  keel::config::Diagnostics diag;
  auto vf = keel::app::load_vehicle_file("config/vehicles/ssn.toml", files, diag);
  if (!vf) {
    state.SkipWithError(diag.text().c_str());
    return;
  }
  const keel::dynamics::Model m(vf->params);
  keel::dynamics::State s;
  s.pos_ned_m.z() = 100.0;
  s.nu << 7.5, 0.4, 0.1, 0.002, 0.003, 0.01;
  s.q_ned_body = keel::dynamics::quat_from_euler(0.02, -0.05, 1.0);
  s.rudder_rad = 0.3;
  s.stern_planes_rad = 0.05;
  s.rpm = 150;
  for (auto _ : state) {
    for (int k = 0; k < 4; ++k) {  // RK4: four evaluations of nu_dot = M^-1 forces
      const keel::dynamics::Vec6 a = m.accelerations(s);
      benchmark::DoNotOptimize(a.data());
    }
  }
}
BENCHMARK(BM_FloorModelArithmetic);

void BM_FloorPlainLoop10k(benchmark::State& state) {
  constexpr size_t n = 10'000;
  std::vector<double> px(n), py(n), pz(n), vx(n, 1.5), vy(n, -2.25), vz(n, 0.1), ax(n, 0.01), ay(n, 0.02),
      az(n, 0.0);
  for (size_t i = 0; i < n; ++i) px[i] = 1321681.23 + static_cast<double>(i);
  double t = 0;
  for (auto _ : state) {
    t += 0.02;
    const double h = 0.5 * t * t;
    for (size_t i = 0; i < n; ++i) {
      px[i] = px[i] + vx[i] * t + ax[i] * h;
      py[i] = py[i] + vy[i] * t + ay[i] * h;
      pz[i] = pz[i] + vz[i] * t + az[i] * h;
    }
    benchmark::DoNotOptimize(px.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_FloorPlainLoop10k)->Unit(benchmark::kMicrosecond);

void BM_FloorAesCmac16(benchmark::State& state) {
  keel::kernel::crew::Cmac mac;
  keel::kernel::crew::Key key{};
  for (size_t i = 0; i < key.size(); ++i) key[i] = static_cast<uint8_t>(i + 1);
  std::string err;
  if (!mac.configure(key, err)) {
    state.SkipWithError(err.c_str());
    return;
  }
  std::array<uint8_t, 16> input{};
  keel::kernel::crew::MacTag tag{};
  for (auto _ : state) {
    ++input[0];
    benchmark::DoNotOptimize(mac.compute(std::span<const uint8_t>(input.data(), 8),
                                         std::span<const uint8_t>(input.data() + 8, 8), tag));
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()));
}
BENCHMARK(BM_FloorAesCmac16);

}  // namespace
