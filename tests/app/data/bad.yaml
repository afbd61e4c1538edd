# A config with a typo and an out-of-range value: check-config must name both.
map:
  resolutoin_m: 0.2
planner:
  samples: -5
