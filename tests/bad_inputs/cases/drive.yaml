# Bad `steercal drive` command lines and files (docs/realtime.md): each is refused before the
# loop starts, with the option or file, the value and the rule; none may write its record.

- name: drive_unknown_input
  args: [drive, --vehicle, "@DATA@/vehicles/reference.yaml", --maneuver, "@DATA@/maneuvers/drive-80kph.yaml", --input, "serial:/dev/ttyS0", --record, "@OUT@/run.csv"]
  exit: 1
  stderr: ["--input 'serial:/dev/ttyS0'", "expected none, udp:ADDR:PORT, joystick[:INDEX] or file:PATH"]

- name: drive_udp_port_out_of_range
  args: [drive, --vehicle, "@DATA@/vehicles/reference.yaml", --maneuver, "@DATA@/maneuvers/drive-80kph.yaml", --input, "udp:127.0.0.1:99999", --record, "@OUT@/run.csv"]
  exit: 1
  stderr: ["--input udp '127.0.0.1:99999'", "the port must be a whole number from 0 to 65535"]

- name: drive_udp_address_not_ipv4
  args: [drive, --vehicle, "@DATA@/vehicles/reference.yaml", --maneuver, "@DATA@/maneuvers/drive-80kph.yaml", --send, "udp:simulator.local:9871", --record, "@OUT@/run.csv"]
  exit: 1
  stderr: ["--send 'simulator.local:9871'", "is not an IPv4 address", "expected ADDR:PORT"]

- name: drive_send_rate_not_dividing_the_rate
  args: [drive, --vehicle, "@DATA@/vehicles/reference.yaml", --maneuver, "@DATA@/maneuvers/drive-80kph.yaml", --send, "udp:127.0.0.1:9", --send-rate, "300", --record, "@OUT@/run.csv"]
  exit: 1
  stderr: ["--send-rate 300 Hz", "the send rate must divide it"]

- name: drive_joystick_without_mapping
  args: [drive, --vehicle, "@DATA@/vehicles/reference.yaml", --maneuver, "@DATA@/maneuvers/drive-80kph.yaml", --input, joystick, --record, "@OUT@/run.csv"]
  exit: 1
  stderr: ["--input joystick needs --joystick-map FILE"]

- name: drive_joystick_mapping_every_problem_at_once
  args: [drive, --vehicle, "@DATA@/vehicles/reference.yaml", --maneuver, "@DATA@/maneuvers/drive-80kph.yaml", --input, "joystick:0", --joystick-map, "@FILES@/joystick-every-problem.yaml", --record, "@OUT@/run.csv"]
  exit: 1
  stderr: ["joystick mapping file", "joystick-every-problem.yaml:2", "steering.axis: got 300", "a whole number from 0 to 255",
           "steering.full_scale_deg", "a positive number", "throttle.released", "an axis reading from -1 to 1",
           "gear_down", "both gear_up and gear_down", "force_feedback.gain: got \"high\"", "pedal"]

- name: drive_closed_loop_driver_maneuver
  args: [drive, --vehicle, "@DATA@/vehicles/reference.yaml", --maneuver, "@DATA@/maneuvers/iso3888-1-80kph.yaml", --record, "@OUT@/run.csv"]
  exit: 1
  stderr: ["iso3888-1-80kph.yaml: driver: a live run is steered and driven by its inputs"]

- name: drive_speed_hold_maneuver
  derive:
    - {from: "@DATA@/maneuvers/step-steer-100kph.yaml", replace: ["speed_hold: false", "speed_hold: true"], to: "@WORK@/m.yaml"}
  args: [drive, --vehicle, "@DATA@/vehicles/reference.yaml", --maneuver, "@WORK@/m.yaml", --record, "@OUT@/run.csv"]
  exit: 1
  stderr: ["m.yaml: speed_hold: true: a live run's throttle and brake are the driver's"]

- name: drive_model4_without_coefficients
  args: [drive, --vehicle, "@DATA@/vehicles/reference.yaml", --maneuver, "@DATA@/maneuvers/drive-80kph.yaml", --model, "4", --record, "@OUT@/run.csv"]
  exit: 1
  stderr: ["model 4 needs its coefficient set", "P_{delta,gamma}_{left,right}.json"]

- name: drive_unknown_model
  args: [drive, --vehicle, "@DATA@/vehicles/reference.yaml", --maneuver, "@DATA@/maneuvers/drive-80kph.yaml", --model, "7", --record, "@OUT@/run.csv"]
  exit: 1
  stderr: ["model '7': expected one of 1, 2, 3, 4, 4k"]

- name: drive_cpu_beyond_the_machine
  args: [drive, --vehicle, "@DATA@/vehicles/reference.yaml", --maneuver, "@DATA@/maneuvers/drive-80kph.yaml", --cpu, "4096", --record, "@OUT@/run.csv"]
  exit: 1
  stderr: ["--cpu 4096: this machine's CPUs are 0 to"]

- name: drive_input_file_missing
  args: [drive, --vehicle, "@DATA@/vehicles/reference.yaml", --maneuver, "@DATA@/maneuvers/drive-80kph.yaml", --input, "file:@WORK@/none.csv", --record, "@OUT@/run.csv"]
  exit: 1
  stderr: ["driver inputs file", "none.csv", "No such file or directory"]
