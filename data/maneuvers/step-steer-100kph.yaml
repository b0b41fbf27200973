# The reference maneuver of docs/reference-car.md (paper Fig. 2-3): 100 km/h, coasting (no speed
# hold), straight for 0.5 s, then the rack ramps to -6 mm over 0.2 s and holds until 5 s.
# With the reference geometry +r steers right, so this is a left turn.
schema: steercal.maneuver/1
name: step steer at 100 km/h
initial_speed_kph: 100
duration: 5.0
speed_hold: false
steering:
  input: rack
  shape: ramp_step
  start: 0.5       # s
  end: 0.7         # s
  value: -0.006    # m
