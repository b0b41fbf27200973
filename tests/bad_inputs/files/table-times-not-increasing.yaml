# A table steer whose times go back at 1.0 s (docs/maneuver-file.md: times strictly increasing),
# with one value fewer than times.
schema: steercal.maneuver/1
name: table steer with times out of order
initial_speed: 20.0
duration: 3.0
steering:
  input: rack
  shape: table
  times: [0.0, 0.5, 1.0, 0.9, 2.0]
  values: [0.0, -0.002, -0.004, -0.004]
