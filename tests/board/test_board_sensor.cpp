// The virtual MPU6050 on the TWI, as the test firmware sees it.
#include <gtest/gtest.h>

#include "board_test_support.hpp"

namespace upright::test {
namespace {

TEST(PilBoardSensor, ServesWhoAmIAtTheSpecAddress) {
  const RobotSpec spec = seed_spec();
  const auto board = started_board(spec);
  EXPECT_EQ(exchange(*board, {'w'}, 3), (Bytes{'w', 0, 0x68}));
  // A pointer write then a one-byte read, both acknowledged at 0x68.
  const auto& twi = board->record().twi;
  ASSERT_EQ(twi.size(), 2u);
  EXPECT_EQ(twi[0].address_7bit, spec.imu.i2c_address);
  EXPECT_FALSE(twi[0].read);
  EXPECT_EQ(twi[0].bytes, (Bytes{0x75}));
  EXPECT_TRUE(twi[1].read);
  EXPECT_TRUE(twi[1].acknowledged);
  EXPECT_EQ(twi[1].bytes, (Bytes{0x68}));
  EXPECT_EQ(board->record().counters.twi_nacks, 0u);
}

TEST(PilBoardSensor, HonoursWritesAndBurstReadsTheModelsImage) {
  RobotSpec spec = quiet_sensor_spec();
  spec.imu.gyro_bias_rad_s = {0.02, -0.03, 0.01};
  spec.imu.accel_bias_m_s2 = {0.3, -0.2, 0.1};
  const auto board = started_board(spec);
  EXPECT_EQ(exchange(*board, {'c', 0x6B, 0x01}, 2), (Bytes{'c', 0}));  // wake, PLL on gyro X
  EXPECT_EQ(exchange(*board, {'c', 0x1B, 0x08}, 2), (Bytes{'c', 0}));  // +-500 dps
  EXPECT_EQ(exchange(*board, {'c', 0x1C, 0x08}, 2), (Bytes{'c', 0}));  // +-4 g
  EXPECT_FALSE(board->sensor().asleep());
  EXPECT_EQ(board->sensor().gyro_range_dps(), 500);
  EXPECT_EQ(board->sensor().accel_range_g(), 4);

  run_windows_to(*board, board->time_s() + 0.010);  // several samples at the new ranges
  const Bytes reply = exchange(*board, {'b'}, 16);
  ASSERT_EQ(reply.size(), 16u);
  EXPECT_EQ(reply[0], 'b');
  EXPECT_EQ(reply[1], 0);
  Mpu6050::Image image{};
  std::copy(reply.begin() + 2, reply.end(), image.begin());
  // At rest on the stand and without noise the image is constant: what the
  // firmware got is what the model holds now, byte for byte.
  EXPECT_EQ(image, board->sensor().output_image());
  EXPECT_EQ(board->record().twi.back().bytes, Bytes(image.begin(), image.end()));

  const Mpu6050Sample sample = decode_output_image(image, 65.5, 8192);
  const double accel_lsb = standard_gravity_m_s2 / 8192, gyro_lsb = radians_per_degree / 65.5;
  EXPECT_NEAR(sample.specific_force_m_s2[0], 0.3, accel_lsb);
  EXPECT_NEAR(sample.specific_force_m_s2[1], -0.2, accel_lsb);
  EXPECT_NEAR(sample.specific_force_m_s2[2], 9.80665 + 0.1, accel_lsb);
  EXPECT_NEAR(sample.angular_rate_rad_s[0], 0.02, gyro_lsb);
  EXPECT_NEAR(sample.angular_rate_rad_s[1], -0.03, gyro_lsb);
  EXPECT_NEAR(sample.angular_rate_rad_s[2], 0.01, gyro_lsb);
}

TEST(PilBoardSensor, AbsentChipIsNackedToTheFirmware) {
  PilOptions options = bench_options();
  Mpu6050Faults absent;
  absent.absent = true;
  options.sensor_faults.push_back({0.0, absent});
  const auto board = started_board(seed_spec(), options);
  EXPECT_EQ(exchange(*board, {'w'}, 3), (Bytes{'w', 1, 0}));
  EXPECT_EQ(board->record().counters.twi_nacks, 1u);
  ASSERT_EQ(board->record().twi.size(), 1u);
  EXPECT_FALSE(board->record().twi[0].acknowledged);
}

TEST(PilBoardSensor, WrongWhoAmIIsServed) {
  PilOptions options = bench_options();
  Mpu6050Faults clone;
  clone.who_am_i = 0x72;
  options.sensor_faults.push_back({0.0, clone});
  const auto board = started_board(seed_spec(), options);
  EXPECT_EQ(exchange(*board, {'w'}, 3), (Bytes{'w', 0, 0x72}));
}

TEST(PilBoardSensor, BusHeldLowTimesOutAndRecoversWhenReleased) {
  const auto board = started_board(seed_spec());
  Mpu6050Faults stuck;
  stuck.sda_held_low = true;
  board->set_sensor_faults(stuck);
  EXPECT_EQ(exchange(*board, {'w'}, 3), (Bytes{'w', 2, 0}));  // TWINT never set after START
  EXPECT_EQ(board->record().twi.size(), 0u);
  board->set_sensor_faults({});
  EXPECT_EQ(exchange(*board, {'w'}, 3), (Bytes{'w', 0, 0x68}));
}

}  // namespace
}  // namespace upright::test
