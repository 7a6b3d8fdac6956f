# expect: 5:21: controller.limits.rearm_tilt_deg: must be smaller than fall_cutoff_deg
controller:
  limits:
    fall_cutoff_deg: 10
    rearm_tilt_deg: 20
