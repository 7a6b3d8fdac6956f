// Shared set-up of the PIL board tests: the seed spec, the test firmware
// (tests/board/fw/pil_test_fw.c), and a request/reply helper over its UART.
#pragma once

#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "upright/pil_board.hpp"
#include "upright/spec_loader.hpp"

namespace upright::test {

using Bytes = std::vector<std::uint8_t>;

inline const char* test_firmware() { return UPRIGHT_PIL_TEST_FW; }

inline RobotSpec seed_spec() { return load_spec(UPRIGHT_SEED_SPEC); }

// A noise-free chip, so that its register image is a known constant at rest.
inline RobotSpec quiet_sensor_spec() {
  RobotSpec spec = seed_spec();
  spec.imu.gyro_noise_density_rad_s_per_sqrt_hz = 0;
  spec.imu.accel_noise_density_m_s2_per_sqrt_hz = 0;
  return spec;
}

// The robot on the bench stand: body clamped, wheels free; nothing falls.
inline PilOptions bench_options() {
  PilOptions options;
  options.plant.mount = Mount::stand;
  return options;
}

// Runs whole lock-step windows (1 ms) until `time_s`.
inline void run_windows_to(PilBoard& board, double time_s) { board.run_until(std::round(time_s * 1e3) * 1e-3); }

// The board run through the test firmware's set-up (its first 2 ms), ready
// for requests. PilBoard does not move, hence the pointer.
inline std::unique_ptr<PilBoard> started_board(const RobotSpec& spec, const PilOptions& options = bench_options()) {
  auto board = std::make_unique<PilBoard>(spec, test_firmware(), options);
  run_windows_to(*board, 0.002);
  return board;
}

// Sends `request` now, runs until `reply_bytes` more bytes came back from
// the AVR or `timeout_s` of AVR time passed; returns what came back.
inline std::vector<std::uint8_t> exchange(PilBoard& board, const std::vector<std::uint8_t>& request,
                                          std::size_t reply_bytes, double timeout_s = 0.05) {
  const std::size_t before = board.record().uart_tx.size();
  board.send(request);
  const double deadline = board.time_s() + timeout_s;
  double t = std::round(board.time_s() * 1e3) * 1e-3;
  while (board.record().uart_tx.size() < before + reply_bytes && board.time_s() < deadline && !board.stopped()) {
    t += 1e-3;
    board.run_until(t);
  }
  std::vector<std::uint8_t> reply;
  for (std::size_t i = before; i < board.record().uart_tx.size(); ++i) reply.push_back(board.record().uart_tx[i].value);
  return reply;
}

}  // namespace upright::test
