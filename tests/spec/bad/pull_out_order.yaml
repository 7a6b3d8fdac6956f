# expect: 7:21: actuator.stepper.pull_out_curve[1].speed_rps: speeds must increase along the curve
actuator:
  type: stepper
  stepper:
    pull_out_curve:
      - {speed_rps: 2, torque_N_m: 0.2}
      - {speed_rps: 1, torque_N_m: 0.1}
