# expect: 3:21: controller.live_tuning_band: must be one of {margins, proved_range}, got
controller:
  live_tuning_band: anything
