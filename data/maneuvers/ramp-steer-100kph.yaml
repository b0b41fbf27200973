# A quasi-steady ramp steer at 100 km/h with speed hold: the rack moves slowly from 0 to
# -8 mm between 1 s and 11 s, sweeping lateral acceleration from zero into the tyres'
# nonlinear range.
schema: steercal.maneuver/1
name: ramp steer at 100 km/h
initial_speed_kph: 100
duration: 12.0
speed_hold: true
steering:
  input: rack
  shape: ramp_step
  start: 1.0       # s
  end: 11.0        # s
  value: -0.008    # m
