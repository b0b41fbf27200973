# The example of docs/maneuver-file.md: a quoted number, a negative duration, a quoted bool
# and a misspelt key, all reported at once.
schema: steercal.maneuver/1
initial_speed: "20"
name: sine with four mistakes
duration: -1
speed_hold: "yes"
steering:
  input: rack
  shape: sine
  start: 0.5
  amplitude: 0.004
  frequncy: 0.5
