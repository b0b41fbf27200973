# The start of a live run (`steercal drive`, docs/realtime.md): the car rolls at 80 km/h in
# its static equilibrium, steered by the steering-wheel angle, with a throttle and a brake;
# the inputs replace the profiles below, which only say which inputs the run takes. The
# duration is the run's unless --duration says otherwise. Run with the tyres' slip mode
# (drive always is; for the replay, `simulate --longitudinal slip`).
schema: steercal.maneuver/1
name: live drive from 80 km/h
initial_speed_kph: 80
duration: 60.0
steering:
  input: steering_wheel
  shape: ramp_step
  start: 0.0
  end: 0.1
  value_deg: 0.0
throttle: {shape: ramp_step, start: 0.0, end: 0.1, value: 0.0}
brake: {shape: ramp_step, start: 0.0, end: 0.1, value: 0.0}
gear: drive
