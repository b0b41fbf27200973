# A sine steer at 80 km/h with speed hold: 0.5 Hz, 4 mm of rack, two cycles after 0.5 s.
schema: steercal.maneuver/1
name: sine steer at 80 km/h
initial_speed_kph: 80
duration: 5.0
speed_hold: true
steering:
  input: rack
  shape: sine
  start: 0.5         # s
  amplitude: 0.004   # m
  frequency: 0.5     # Hz
  cycles: 2
