schema: steercal.maneuver/1
name: steering-wheel table at 25 m/s
initial_speed: 25
duration: 4.0
steering:
  input: steering_wheel
  shape: table
  times: [0.0, 0.5, 1.0, 2.0, 3.0]
  values_deg: [0, 0, 30, -30, 0]
