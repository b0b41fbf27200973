# Torque mode (docs/maneuver-file.md): at 100 km/h, coasting, the driver's torque on the
# steering wheel ramps to 2 N·m between 0.5 s and 0.7 s and is held. The rack is free: the
# steering column, the tyres and the car decide where it goes. +2 N·m turns the wheel as a
# positive rack does, so with the reference geometry this is a right turn.
schema: steercal.maneuver/1
name: torque step at 100 km/h
initial_speed_kph: 100
duration: 5.0
speed_hold: false
steering:
  input: steering_wheel_torque
  shape: ramp_step
  start: 0.5       # s
  end: 0.7         # s
  value_nm: 2.0    # N·m
