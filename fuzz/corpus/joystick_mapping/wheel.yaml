schema: steercal.joystick/1
steering: {axis: 0, full_scale_deg: 450, invert: true}
throttle: {axis: 2, released: 1.0, pressed: -1.0}
brake: {axis: 3, released: 1.0, pressed: -1.0}
gear_up: {button: 5}
gear_down: {button: 4}
force_feedback: {gain: 0.8, max_torque_nm: 6.0}
