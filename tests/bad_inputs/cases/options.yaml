# Bad command lines, across the subcommands. steercal exits with 1 on an error it reports
# itself ("steercal CMD: error: ..."), and with CLI11's own code on an option CLI11 refuses:
# 105 a value out of its range or choices, 106 a required option missing, 109 an unknown
# argument, 114 an option given too often.

# check and the program itself
- name: options_no_subcommand
  args: []
  exit: 106
  stderr: ["A subcommand is required"]

- name: options_unknown_subcommand
  args: [frobnicate]
  exit: 109
  stderr: ["'frobnicate' is not a steercal command; expected one of check, corner, sweep"]

- name: options_check_without_vehicle
  args: [check]
  exit: 106
  stderr: ["--vehicle is required"]

- name: options_unknown_option
  args: [check, --vehicle, "@DATA@/vehicles/reference.yaml", --bogus]
  exit: 109
  stderr: ["The following argument was not expected: --bogus"]

- name: options_vehicle_given_twice
  args: [check, --vehicle, "@DATA@/vehicles/reference.yaml", --vehicle, "@DATA@/vehicles/compact.yaml"]
  exit: 114
  stderr: ["--vehicle: At Most 1 required but received 2"]

# corner: values with units
- name: options_corner_rack_in_degrees
  args: [corner, --vehicle, "@DATA@/vehicles/reference.yaml", --rack, 5deg, --height, "0"]
  exit: 1
  stderr: ["--rack '5deg': unit 'deg' is the wrong kind", "expected a length"]

- name: options_corner_unknown_unit
  args: [corner, --vehicle, "@DATA@/vehicles/reference.yaml", --rack, 5xx, --height, "0"]
  exit: 1
  stderr: ["--rack '5xx': unknown unit 'xx'", "with a unit mm or m"]

- name: options_corner_roll_in_millimetres
  args: [corner, --vehicle, "@DATA@/vehicles/reference.yaml", --rack, 5mm, --height, "0", --roll, 5mm]
  exit: 1
  stderr: ["--roll '5mm': unit 'mm' is the wrong kind", "expected an angle"]

- name: options_corner_rack_beyond_its_travel
  args: [corner, --vehicle, "@DATA@/vehicles/reference.yaml", --rack, 80mm, --height, "0"]
  exit: 1
  stderr: ["steercal corner: error: the pose cannot be assembled on every wheel"]

- name: options_corner_roll_of_1e308
  args: [corner, --vehicle, "@DATA@/vehicles/reference.yaml", --rack, "0", --height, "0", --roll, "1e308"]
  exit: 1
  stderr: ["--roll 1e308", "at most 45 deg"]

# sweep: grids, the row limit and the output
- name: options_sweep_grid_beyond_max_rows
  args: [sweep, --vehicle, "@DATA@/vehicles/reference.yaml", "--rack=-74.5mm:74.5mm:10000000", "--height=-80mm:80mm:21", --out, "@OUT@/s.csv"]
  exit: 1
  timeout: 10
  stderr: ["the grid is 10000000 rack × 21 height × 1 roll values × 2 sides = 4.2e+08 rows",
           "about 504 GB of memory and 202 GB of CSV", "the limit is 5e+05 rows (raise it with --max-rows)"]

- name: options_sweep_refused_grid_leaves_the_old_table
  derive:
    - {text: "an earlier table\n", to: "@OUT@/s.csv", unchanged: true}
    - {text: "{}\n", to: "@OUT@/s.json", unchanged: true}
  args: [sweep, --vehicle, "@DATA@/vehicles/reference.yaml", "--rack=-74.5mm:74.5mm:10000000", "--height=-80mm:80mm:21", --out, "@OUT@/s.csv"]
  exit: 1
  stderr: ["4.2e+08 rows", "raise it with --max-rows"]

- name: options_sweep_negative_max_rows
  args: [sweep, --vehicle, "@DATA@/vehicles/reference.yaml", "--rack=-10mm:10mm:3", "--height=-10mm:10mm:3", --max-rows, "-1", --out, "@OUT@/s.csv"]
  exit: 105
  stderr: ["--max-rows", "-1"]

- name: options_sweep_too_few_values
  args: [sweep, --vehicle, "@DATA@/vehicles/reference.yaml", "--rack=-74.5mm:74.5mm:0", "--height=-10mm:10mm:3", --out, "@OUT@/s.csv"]
  exit: 1
  stderr: ["--rack '-74.5mm:74.5mm:0': N must be a whole number of at least 2, got '0'"]

- name: options_sweep_fractional_count
  args: [sweep, --vehicle, "@DATA@/vehicles/reference.yaml", "--rack=-10mm:10mm:2.5", "--height=-10mm:10mm:3", --out, "@OUT@/s.csv"]
  exit: 1
  stderr: ["--rack '-10mm:10mm:2.5': N must be a whole number of at least 2, got '2.5'"]

- name: options_sweep_min_above_max
  args: [sweep, --vehicle, "@DATA@/vehicles/reference.yaml", "--rack=10mm:-10mm:5", "--height=-10mm:10mm:3", --out, "@OUT@/s.csv"]
  exit: 1
  stderr: ["--rack '10mm:-10mm:5': MIN must be less than MAX"]

- name: options_sweep_range_without_count
  args: [sweep, --vehicle, "@DATA@/vehicles/reference.yaml", "--rack=-10mm:10mm", "--height=-10mm:10mm:3", --out, "@OUT@/s.csv"]
  exit: 1
  stderr: ["--rack '-10mm:10mm': expected MIN:MAX:N or a single value"]

- name: options_sweep_out_is_a_directory
  args: [sweep, --vehicle, "@DATA@/vehicles/reference.yaml", "--rack=-10mm:10mm:3", "--height=-10mm:10mm:3", --out, "@OUT@", --quiet]
  exit: 1
  stderr: ["cannot write the output '@OUT@': Is a directory"]

- name: options_sweep_out_is_a_socket
  derive:
    - {make: socket, to: "@WORK@/out.sock"}
  args: [sweep, --vehicle, "@DATA@/vehicles/reference.yaml", "--rack=-10mm:10mm:3", "--height=-10mm:10mm:3", --out, "@WORK@/out.sock", --quiet]
  exit: 1
  stderr: ["cannot write the output '@WORK@/out.sock'", "steercal replaces only regular files"]

# fit
- name: options_fit_unknown_form
  args: [fit, --sweep, "@FIXTURE@/sweep.csv", --form, eq21, --target, delta, --out, "@OUT@/f.json"]
  exit: 105
  stderr: ["--form: Check eq21 value in {bspline->3,eq19->0,eq20->1,poly->2}"]

- name: options_fit_bspline_in_the_road_frame
  args: [fit, --sweep, "@FIXTURE@/sweep.csv", --form, bspline, --target, delta, --frame, road, --out, "@OUT@/f.json"]
  exit: 1
  stderr: ["--frame road: the bspline form is a function of (z, r) only", "fit it in the chassis frame"]

- name: options_fit_bspline_no_intervals
  args: [fit, --sweep, "@FIXTURE@/sweep.csv", --form, bspline, --target, wc_y, --intervals-r, "0", --out, "@OUT@/f.json"]
  exit: 105
  stderr: ["--intervals-r: Value 0 not in range 1 to 64"]

- name: options_fit_bspline_negative_smoothing
  args: [fit, --sweep, "@FIXTURE@/sweep.csv", --form, bspline, --target, wc_y, --smoothing, "-1", --out, "@OUT@/f.json"]
  exit: 105
  stderr: ["--smoothing: got -1; expected a finite number >= 0"]

- name: options_fit_bspline_more_intervals_than_samples_shape
  args: [fit, --sweep, "@FIXTURE@/sweep.csv", --form, bspline, --target, wc_y, --intervals-z, "64", --intervals-r, "64", --smoothing, "0", --out, "@OUT@/f.json"]
  exit: 1
  stderr: ["samples for 4489 coefficients; use fewer intervals"]

- name: options_fit_degree_beyond_8
  args: [fit, --sweep, "@FIXTURE@/sweep.csv", --form, eq20, --target, delta, --degree-r, "9", --out, "@OUT@/f.json"]
  exit: 105
  stderr: ["--degree-r: Value 9 not in range 0 to 8"]

- name: options_fit_loss_scale_in_millimetres
  args: [fit, --sweep, "@FIXTURE@/sweep.csv", --form, eq20, --target, delta, --loss, huber, --loss-scale, 5mm, --out, "@OUT@/f.json"]
  exit: 1
  stderr: ["--loss-scale '5mm': unit 'mm' is the wrong kind", "expected an angle"]

- name: options_fit_range_min_above_max
  args: [fit, --sweep, "@FIXTURE@/sweep.csv", --form, eq20, --target, delta, "--r-range=10mm:-10mm", --out, "@OUT@/f.json"]
  exit: 1
  stderr: ["--r-range '10mm:-10mm': MIN must be less than MAX"]

- name: options_fit_zero_edge_weight
  args: [fit, --sweep, "@FIXTURE@/sweep.csv", --form, eq20, --target, delta, --edge-weight, "0", --out, "@OUT@/f.json"]
  exit: 105
  stderr: ["--edge-weight", "0"]

# simulate: step settings, models and outputs
- name: options_simulate_zero_step
  args: [simulate, --vehicle, "@DATA@/vehicles/reference.yaml", --maneuver, "@DATA@/maneuvers/step-steer-100kph.yaml", --model, linear, --dt, "0", --out, "@OUT@/run.csv"]
  exit: 105
  stderr: ["--dt", "0"]

- name: options_simulate_negative_output_interval
  args: [simulate, --vehicle, "@DATA@/vehicles/reference.yaml", --maneuver, "@DATA@/maneuvers/step-steer-100kph.yaml", --model, linear, --output-dt, "-1", --out, "@OUT@/run.csv"]
  exit: 105
  stderr: ["--output-dt", "-1"]

- name: options_simulate_linear_step_beyond_its_stability_limit
  args: [simulate, --vehicle, "@DATA@/vehicles/reference.yaml", --maneuver, "@DATA@/maneuvers/step-steer-100kph.yaml", --model, linear, --dt, "0.5", --out, "@OUT@/run.csv"]
  exit: 1
  stderr: ["the step 0.5 s is beyond the linear model's stability limit", "RK4 is stable up to 0.473 s", "use a smaller step"]

- name: options_simulate_failed_run_leaves_the_old_output
  derive:
    - {text: "an earlier run\n", to: "@OUT@/run.csv", unchanged: true}
  args: [simulate, --vehicle, "@DATA@/vehicles/reference.yaml", --maneuver, "@DATA@/maneuvers/step-steer-100kph.yaml", --model, linear, --dt, "0.5", --out, "@OUT@/run.csv"]
  exit: 1
  stderr: ["beyond the linear model's stability limit"]

- name: options_simulate_step_of_1e_9
  args: [simulate, --vehicle, "@DATA@/vehicles/reference.yaml", --maneuver, "@DATA@/maneuvers/step-steer-100kph.yaml", --model, linear, --dt, "1e-9", --out, "@OUT@/run.csv"]
  exit: 1
  timeout: 3
  stderr: ["at a step of 1e-09 s is 5e+09 steps", "--max-steps"]

- name: options_simulate_output_interval_not_a_whole_number_of_steps
  args: [simulate, --vehicle, "@DATA@/vehicles/reference.yaml", --maneuver, "@DATA@/maneuvers/step-steer-100kph.yaml", --model, linear, --dt, "0.01", --output-dt, "0.015", --out, "@OUT@/run.csv"]
  exit: 1
  stderr: ["the output interval 0.015 s is not a whole number of steps of 0.01 s", "such as 0.02 s"]

- name: options_simulate_model_4_without_coeffs
  args: [simulate, --vehicle, "@DATA@/vehicles/reference.yaml", --maneuver, "@DATA@/maneuvers/step-steer-100kph.yaml", --model, "4", --out, "@OUT@/run.csv"]
  exit: 1
  stderr: ["--model 4 needs --coeffs PREFIX"]

- name: options_simulate_unknown_model
  args: [simulate, --vehicle, "@DATA@/vehicles/reference.yaml", --maneuver, "@DATA@/maneuvers/step-steer-100kph.yaml", --model, "5", --out, "@OUT@/run.csv"]
  exit: 105
  stderr: ["--model: 5 not in {1,2,3,4,4k,linear}"]

- name: options_simulate_unknown_integrator
  args: [simulate, --vehicle, "@DATA@/vehicles/reference.yaml", --maneuver, "@DATA@/maneuvers/step-steer-100kph.yaml", --model, linear, --integrator, rk5, --out, "@OUT@/run.csv"]
  exit: 105
  stderr: ["--integrator: rk5 not in {euler,semi-euler,rk4,adaptive}"]

- name: options_simulate_out_is_a_directory
  args: [simulate, --vehicle, "@DATA@/vehicles/reference.yaml", --maneuver, "@DATA@/maneuvers/step-steer-100kph.yaml", --model, linear, --out, "@OUT@"]
  exit: 1
  stderr: ["cannot write the output '@OUT@': Is a directory"]

- name: options_simulate_out_is_a_socket
  derive:
    - {make: socket, to: "@WORK@/out.sock"}
  args: [simulate, --vehicle, "@DATA@/vehicles/reference.yaml", --maneuver, "@DATA@/maneuvers/step-steer-100kph.yaml", --model, linear, --out, "@WORK@/out.sock"]
  exit: 1
  stderr: ["cannot write the output '@WORK@/out.sock'", "steercal replaces only regular files"]

# compare, bench, crv, tune and pipeline
- name: options_compare_model_4_without_coeffs
  args: [compare, --vehicle, "@DATA@/vehicles/reference.yaml", --maneuver, "@DATA@/maneuvers/step-steer-100kph.yaml", --models, "linear,4", --reference, linear, --out, "@OUT@/c"]
  exit: 1
  stderr: ["Model 4 is among --models but --coeffs PREFIX is not given", "leave 4 out of --models"]

- name: options_compare_unknown_model
  args: [compare, --vehicle, "@DATA@/vehicles/reference.yaml", --maneuver, "@DATA@/maneuvers/step-steer-100kph.yaml", --models, "linear,9", --out, "@OUT@/c"]
  exit: 105
  stderr: ["--models: 9 not in {1,2,3,4,4k,linear}"]

- name: options_compare_out_is_a_file
  derive:
    - {text: "not a directory\n", to: "@WORK@/afile"}
  args: [compare, --vehicle, "@DATA@/vehicles/reference.yaml", --maneuver, "@DATA@/maneuvers/step-steer-100kph.yaml", --models, "linear,2", --reference, "2", --out, "@WORK@/afile"]
  exit: 1
  stderr: ["--out", "@WORK@/afile", "is not a directory"]

- name: options_bench_zero_repeats
  args: [bench, --vehicle, "@DATA@/vehicles/reference.yaml", --maneuver, "@DATA@/maneuvers/step-steer-100kph.yaml", --repeats, "0", --out, "@OUT@/b"]
  exit: 105
  stderr: ["--repeats: Value 0 not in range 1 to 1000"]

- name: options_bench_out_is_a_socket
  derive:
    - {make: socket, to: "@WORK@/out.sock"}
  args: [bench, --vehicle, "@DATA@/vehicles/reference.yaml", --maneuver, "@DATA@/maneuvers/step-steer-100kph.yaml", --models, "2", --no-peer, --repeats, "1", --out, "@WORK@/out.sock"]
  exit: 1
  stderr: ["--out", "@WORK@/out.sock", "is not a directory"]

- name: options_bench_linear_is_not_a_bench_model
  args: [bench, --vehicle, "@DATA@/vehicles/reference.yaml", --maneuver, "@DATA@/maneuvers/step-steer-100kph.yaml", --models, linear, --out, "@OUT@/b"]
  exit: 105
  stderr: ["--models: linear not in {1,2,3,4,4k}"]

- name: options_crv_fewer_than_four_speeds
  args: [crv, --vehicle, "@DATA@/vehicles/reference.yaml", --coeffs, "@FIXTURE@/eq19", --maneuver, "@DATA@/maneuvers/step-steer-100kph.yaml", --speeds, "40,60", --out, "@OUT@/crv"]
  exit: 1
  stderr: ["C_r(V) is a cubic: it needs four or more distinct speeds, got 2"]

- name: options_crv_zero_step
  args: [crv, --vehicle, "@DATA@/vehicles/reference.yaml", --coeffs, "@FIXTURE@/eq19", --maneuver, "@DATA@/maneuvers/step-steer-100kph.yaml", --dt, "0", --out, "@OUT@/crv"]
  exit: 105
  stderr: ["--dt", "0"]

- name: options_tune_weights_unknown_channel
  args: [tune, --vehicle, "@DATA@/vehicles/reference.yaml", --coeffs, "@FIXTURE@/eq20", --weights, "ay=2,sideslip=1", --out, "@OUT@/t"]
  exit: 1
  stderr: ["--weights 'sideslip=1': expected CHANNEL=WEIGHT, CHANNEL one of ay, yaw_rate, roll_rate or roll"]

- name: options_tune_weights_negative
  args: [tune, --vehicle, "@DATA@/vehicles/reference.yaml", --coeffs, "@FIXTURE@/eq20", --weights, "roll=-1", --out, "@OUT@/t"]
  exit: 1
  stderr: ["--weights 'roll=-1': the weight '-1' must be a finite number >= 0"]

- name: options_tune_weights_all_zero
  args: [tune, --vehicle, "@DATA@/vehicles/reference.yaml", --coeffs, "@FIXTURE@/eq20", --weights, "ay=0,yaw_rate=0,roll_rate=0,roll=0", --out, "@OUT@/t"]
  exit: 1
  stderr: ["--weights: at least one weight must be above 0"]

- name: options_tune_unknown_algorithm
  args: [tune, --vehicle, "@DATA@/vehicles/reference.yaml", --coeffs, "@FIXTURE@/eq20", --algorithm, foo, --out, "@OUT@/t"]
  exit: 105
  stderr: ["--algorithm: foo not in {cobyla,bobyqa,direct-l,crs2}"]

- name: options_tune_too_few_evaluations
  args: [tune, --vehicle, "@DATA@/vehicles/reference.yaml", --coeffs, "@FIXTURE@/eq20", --evaluations, "0", --out, "@OUT@/t"]
  exit: 105
  stderr: ["--evaluations: Value 0 not in range 17 to 100000"]

- name: options_pipeline_out_is_a_file
  derive:
    - {text: "not a directory\n", to: "@WORK@/afile"}
  args: [pipeline, --vehicle, "@DATA@/vehicles/reference.yaml", --out, "@WORK@/afile"]
  exit: 1
  stderr: ["--out", "@WORK@/afile", "is not a directory"]
