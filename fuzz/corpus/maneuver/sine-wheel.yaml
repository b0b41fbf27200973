schema: steercal.maneuver/1
name: steering-wheel sine
initial_speed_kph: 60
duration: 6
speed_hold: true
steering: {input: steering_wheel, shape: sine, start: 1, amplitude_deg: 45, frequency: 0.7}
