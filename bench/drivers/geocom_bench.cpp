// geocom_bench.cpp: costs of the GeoCOM codec on the per-measurement path.
#include "drivers/geocom/codec.hpp"
#include "drivers/geocom/rpc_aut.hpp"
#include "drivers/geocom/rpc_tmc.hpp"

#include <benchmark/benchmark.h>

#include <string>

namespace {

using namespace gyrorts::geocom;

const std::string full_meas_line =
    "%R1P,0,1234:0,0.785398163397448,1.5707963267949,0.0000048481368,0.0000123,-0.0000456,"
    "0.0000015,76.58812345,123456789";

// Parse a TMC_GetFullMeas reply line and decode it into its struct.
void parse_full_meas(benchmark::State& state) {
  for (auto _ : state) {
    auto r = parse_reply(full_meas_line);
    auto m = parse_tmc_get_full_meas(*r);
    benchmark::DoNotOptimize(m);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(full_meas_line.size()));
}
BENCHMARK(parse_full_meas);

// Frame the same reply from a stream (with CR LF) and parse it.
void frame_and_parse_full_meas(benchmark::State& state) {
  const std::string wire = full_meas_line + "\r\n";
  line_framer framer;
  for (auto _ : state) {
    framer.feed(wire);
    auto line = framer.next();
    auto r = parse_reply(**line);
    auto m = parse_tmc_get_full_meas(*r);
    benchmark::DoNotOptimize(m);
  }
}
BENCHMARK(frame_and_parse_full_meas);

// Build and encode an AUT_MakePositioning request (two doubles at full precision).
void encode_positioning(benchmark::State& state) {
  for (auto _ : state) {
    request q = aut_make_positioning_request(0.785398163397448, 1.5707963267949, pos_mode::precise,
                                             atr_mode::position);
    q.trid = 1234;
    std::string wire = encode_request(q);
    benchmark::DoNotOptimize(wire);
  }
}
BENCHMARK(encode_positioning);

// Encode a TMC_GetFullMeas request, the one sent for every measurement.
void encode_full_meas_request(benchmark::State& state) {
  for (auto _ : state) {
    request q = tmc_get_full_meas_request(std::chrono::milliseconds(1000), incline_prg::automatic);
    q.trid = 1234;
    std::string wire = encode_request(q);
    benchmark::DoNotOptimize(wire);
  }
}
BENCHMARK(encode_full_meas_request);

void crc16(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(crc16_arc(full_meas_line));
}
BENCHMARK(crc16);

}  // namespace

BENCHMARK_MAIN();
