schema: steercal.joystick/1
steering: {axis: 300, full_scale_deg: -90}
throttle: {axis: 1, released: 2, pressed: 1}
gear_down: {button: 4}
force_feedback: {gain: "high", max_torque_nm: 0}
pedal: {axis: 2}
