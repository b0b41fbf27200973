schema: steercal.maneuver/1
initial_speed: 20.0
duration: 3
steering:
  input: steering_wheel
  shape: ramp_step
  start: 0.2
  end: 0.4
  value_deg: -90
