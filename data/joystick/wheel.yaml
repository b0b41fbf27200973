# A steering wheel with pedals (`steercal drive --input joystick --joystick-map`,
# docs/realtime.md, "Joystick mapping"). Axes and buttons differ from device to device:
# `steercal drive --list-joysticks` lists them, and `jstest` (joystick package) shows which
# axis moves. This one: the wheel on axis 0 with 900° lock to lock, pedals reading +1 at
# rest and -1 fully down, paddles on buttons 4 and 5.
schema: steercal.joystick/1
steering: {axis: 0, full_scale_deg: 450, invert: true}
throttle: {axis: 2, released: 1.0, pressed: -1.0}
brake: {axis: 3, released: 1.0, pressed: -1.0}
gear_up: {button: 5}
gear_down: {button: 4}
force_feedback: {gain: 0.8, max_torque_nm: 6.0}
