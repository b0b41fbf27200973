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
  stderr: ["--model 4 needs --coeffs PREFIX", "PREFIX_{delta,gamma}_{left,right}.json"]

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

- name: drive_duration_beyond_the_limit
  args: [drive, --vehicle, "@DATA@/vehicles/reference.yaml", --maneuver, "@DATA@/maneuvers/drive-80kph.yaml", --duration, "1e300", --record, "@OUT@/run.csv"]
  exit: 1
  stderr: ["--duration 1e+300 s: at most 1e+07 s"]

- name: drive_duration_below_one_step
  args: [drive, --vehicle, "@DATA@/vehicles/reference.yaml", --maneuver, "@DATA@/maneuvers/drive-80kph.yaml", --duration, "1e-9", --record, "@OUT@/run.csv"]
  exit: 1
  stderr: ["--duration 1e-09 s: shorter than one step of 0.001 s"]

- name: drive_input_timeout_of_1e10_s
  args: [drive, --vehicle, "@DATA@/vehicles/reference.yaml", --maneuver, "@DATA@/maneuvers/drive-80kph.yaml", --input, "udp:127.0.0.1:0", --input-timeout, "1e10", --record, "@OUT@/run.csv"]
  exit: 1
  stderr: ["--input-timeout 1e+10 s: expected from 1e-06 s to 3600 s"]

- name: drive_status_interval_of_1e10_s
  args: [drive, --vehicle, "@DATA@/vehicles/reference.yaml", --maneuver, "@DATA@/maneuvers/drive-80kph.yaml", --status-interval, "1e10", --record, "@OUT@/run.csv"]
  exit: 1
  stderr: ["--status-interval 1e+10 s: at most 86400 s"]

- name: drive_cueing_point_not_a_number
  args: [drive, --vehicle, "@DATA@/vehicles/reference.yaml", --maneuver, "@DATA@/maneuvers/drive-80kph.yaml", --cueing-point, "1e400", "0", "0", --record, "@OUT@/run.csv"]
  exit: 105
  stderr: ["--cueing-point", "got 1e400; expected a finite number"]

- name: drive_send_rate_without_send
  args: [drive, --vehicle, "@DATA@/vehicles/reference.yaml", --maneuver, "@DATA@/maneuvers/drive-80kph.yaml", --send-rate, "100", --record, "@OUT@/run.csv"]
  exit: 1
  stderr: ["--send-rate needs --send udp:ADDR:PORT"]

- name: drive_record_and_summary_the_same_file
  args: [drive, --vehicle, "@DATA@/vehicles/reference.yaml", --maneuver, "@DATA@/maneuvers/drive-80kph.yaml", --record, "@OUT@/run.csv", --summary, "@OUT@/run.csv"]
  exit: 1
  stderr: ["--record and --summary name the same file"]

- name: drive_input_table_gear_beyond_the_gearbox
  derive:
    - {text: "t_s,steering_wheel_angle_rad,throttle,gear,brake\n0,0,0.1,2,0\n0.5,0.1,0.1,9,0\n", to: "@WORK@/in.csv"}
  args: [drive, --vehicle, "@DATA@/vehicles/reference.yaml", --maneuver, "@DATA@/maneuvers/drive-80kph.yaml", --input, "file:@WORK@/in.csv", --record, "@OUT@/run.csv"]
  exit: 1
  stderr: ["in.csv: gear 9 at t_s = 0.5 (data row 2): the gearbox has 5 forward gears"]

- name: drive_joystick_on_a_rack_steered_maneuver
  args: [drive, --vehicle, "@DATA@/vehicles/reference.yaml", --maneuver, "@DATA@/maneuvers/step-steer-100kph.yaml", --input, joystick, --joystick-map, "@DATA@/joystick/wheel.yaml", --record, "@OUT@/run.csv"]
  exit: 1
  stderr: ["step-steer-100kph.yaml steers by the rack", "give the maneuver steering.input: steering_wheel"]
