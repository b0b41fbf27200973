schema: steercal.joystick/1
steering:
  axis: 0
  full_scale_nm: 4
throttle:
  axis: 5
  released: -1
  pressed: 1
