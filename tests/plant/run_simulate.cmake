# `upright simulate` end to end: LQR balances from 10 degrees and writes a CSV
# whose header names every column with its unit, MPU6050 registers included;
# its last row is upright and the gyro register reads the spec's bias.
set(csv "${WORK_DIR}/lqr-10deg.csv")
file(REMOVE "${csv}")
execute_process(COMMAND ${UPRIGHT} simulate ${SPEC} --controller lqr --initial-tilt-deg 10 --seconds 3 --csv ${csv}
  RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "exit status ${status}\n${out}\n${err}")
endif()
file(STRINGS "${csv}" rows)
list(LENGTH rows count)
if(NOT count EQUAL 1502)  # header + 3 s at 500 Hz + the initial instant
  message(FATAL_ERROR "expected 1502 lines, got ${count}")
endif()
list(GET rows 0 header)
foreach(column time_s tilt_rad tilt_rate_rad_s commanded_left_microsteps actual_left_microsteps
               motor_torque_left_N_m mpu6050_accel_x_lsb mpu6050_accel_z_lsb mpu6050_gyro_y_lsb)
  string(FIND "${header}" "${column}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "CSV header lacks ${column}: ${header}")
  endif()
endforeach()
string(REPLACE "," ";" names "${header}")
list(FIND names tilt_rad tilt_index)
list(FIND names mpu6050_gyro_y_lsb gyro_index)
list(GET rows -1 last)
string(REPLACE "," ";" last "${last}")
list(GET last ${tilt_index} tilt)
list(GET last ${gyro_index} gyro)
# Final tilt under 0.1 degree; gyro y at rest: -2 deg/s bias x 131 LSB = -262, noise a few LSB.
if(tilt GREATER 0.00175 OR tilt LESS -0.00175)
  message(FATAL_ERROR "final tilt ${tilt} rad")
endif()
if(gyro GREATER -250 OR gyro LESS -275)
  message(FATAL_ERROR "gyro_y register ${gyro} LSB, expected about -262")
endif()
# Bad input: exit 2 and no CSV.
file(REMOVE "${csv}")
execute_process(COMMAND ${UPRIGHT} simulate ${SPEC}.missing --csv ${csv} RESULT_VARIABLE status ERROR_QUIET OUTPUT_QUIET)
if(NOT status EQUAL 2 OR EXISTS "${csv}")
  message(FATAL_ERROR "a missing spec gave status ${status} or wrote the CSV")
endif()
