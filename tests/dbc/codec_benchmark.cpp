// Cost of the generated codecs and the receive gate on the host CPU (figures only; the
// firmware's WCET budget is checked by the profiler, not here).
#include <benchmark/benchmark.h>

#include <cstdint>

#include "can_dbc/greenwave_dbc.hpp"
#include "firmware/can_codec/frame_decoder.hpp"
#include "firmware/can_codec/frame_encoder.hpp"
#include "firmware/e2e/crc8_sae_j1850.hpp"

namespace {

void BM_PackVehicleState(benchmark::State& state) {
  gw::dbc::VehicleState m;
  m.speed = 13.37;
  m.accel = -0.5;
  m.position = 1234.56;
  std::uint8_t data[8];
  for (auto _ : state) {
    benchmark::DoNotOptimize(gw::dbc::pack(m, data));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_PackVehicleState);

void BM_UnpackSpatLight(benchmark::State& state) {
  std::uint8_t data[8] = {0x00, 0xD0, 0x1E, 0xB0, 0x04, 0x5A, 0x0D, 0xC0};
  gw::dbc::SpatLight0 m;
  for (auto _ : state) {
    benchmark::DoNotOptimize(data);  // the bytes escape: no constant folding of the unpack
    benchmark::ClobberMemory();
    benchmark::DoNotOptimize(gw::dbc::unpack(data, 8, m));
    benchmark::DoNotOptimize(m);
  }
}
BENCHMARK(BM_UnpackSpatLight);

void BM_Crc8Frame(benchmark::State& state) {
  std::uint8_t data[9] = {0x00, 0x11, 1, 2, 3, 4, 5, 6, 7};
  for (auto _ : state) {
    benchmark::DoNotOptimize(data);
    benchmark::ClobberMemory();
    benchmark::DoNotOptimize(gw::fw::crc8_sae_j1850_zero(data, 9));
  }
}
BENCHMARK(BM_Crc8Frame);

// Full receive path of one control tick's frame: ID lookup, DLC, E2E, unpack, hand-over.
void BM_DecodeVehicleStateFrame(benchmark::State& state) {
  gw::fw::FrameEncoder enc;
  gw::fw::FrameDecoder dec(gw::dbc::Node::ecu);
  gw::dbc::VehicleState m;
  m.speed = 13.37;
  gw::hal::CanFrame frames[15];
  for (auto& f : frames) {
    (void)enc.encode(m, f);
  }
  std::uint32_t now = 0;
  std::size_t i = 0;
  double sink = 0;
  for (auto _ : state) {
    const auto r = dec.decode(frames[i], now, [&sink](const auto& msg) {
      if constexpr (requires { msg.speed; }) {
        sink += msg.speed;
      }
    });
    benchmark::DoNotOptimize(r);
    i = (i + 1) % 15;
    now += 10;
  }
  benchmark::DoNotOptimize(sink);
}
BENCHMARK(BM_DecodeVehicleStateFrame);

}  // namespace

BENCHMARK_MAIN();
