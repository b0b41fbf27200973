# Bad sweep tables and sidecars (`steercal fit --sweep`; docs/kinematics.md). Each case
# copies the fixture's sweep (@FIXTURE@/sweep.csv and its sidecar sweep.json) to @WORK@/s.csv
# and s.json and breaks one of them; fit must refuse it and write no coefficient file and no
# report.

- name: sweep_truncated_row
  derive:
    - {from: "@FIXTURE@/sweep.csv", drop_tail: 300, to: "@WORK@/s.csv"}
    - {from: "@FIXTURE@/sweep.json", to: "@WORK@/s.json"}
  args: [fit, --sweep, "@WORK@/s.csv", --form, eq20, --target, delta, --side, both, --out, "@OUT@/f.json"]
  exit: 1
  stderr: ["sweep table @WORK@/s.csv:151", "got 'right,0.02,0.04,", "expected 27 cells, got "]

- name: sweep_non_numeric_cell
  derive:
    - {from: "@FIXTURE@/sweep.csv", replace: ["left,-0.02,-0.04,0,ok,", "left,-0.02,-0.04,0,ok,abc"], to: "@WORK@/s.csv"}
    - {from: "@FIXTURE@/sweep.json", to: "@WORK@/s.json"}
  args: [fit, --sweep, "@WORK@/s.csv", --form, eq20, --target, delta, --side, both, --out, "@OUT@/f.json"]
  exit: 1
  stderr: ["sweep table @WORK@/s.csv:3: column 'delta_chassis_rad': got 'abc0.14", "expected a finite number"]

- name: sweep_number_too_large_for_a_double
  derive:
    - {from: "@FIXTURE@/sweep.csv", replace: ["left,-0.02,-0.04,0,ok,", "left,-0.02,-0.04,0,ok,1e400"], to: "@WORK@/s.csv"}
    - {from: "@FIXTURE@/sweep.json", to: "@WORK@/s.json"}
  args: [fit, --sweep, "@WORK@/s.csv", --form, eq20, --target, delta, --side, both, --out, "@OUT@/f.json"]
  exit: 1
  stderr: ["s.csv:3: column 'delta_chassis_rad': got '1e4000.14", "expected a finite number"]

- name: sweep_unknown_side
  derive:
    - {from: "@FIXTURE@/sweep.csv", replace: ["left,-0.02,-0.04,0,ok,", "middle,-0.02,-0.04,0,ok,"], to: "@WORK@/s.csv"}
    - {from: "@FIXTURE@/sweep.json", to: "@WORK@/s.json"}
  args: [fit, --sweep, "@WORK@/s.csv", --form, eq20, --target, delta, --side, both, --out, "@OUT@/f.json"]
  exit: 1
  stderr: ["s.csv:3: column 'side': got 'middle'", "'left' or 'right'"]

- name: sweep_unknown_status
  derive:
    - {from: "@FIXTURE@/sweep.csv", replace: ["left,-0.02,-0.04,0,ok,", "left,-0.02,-0.04,0,great,"], to: "@WORK@/s.csv"}
    - {from: "@FIXTURE@/sweep.json", to: "@WORK@/s.json"}
  args: [fit, --sweep, "@WORK@/s.csv", --form, eq20, --target, delta, --side, both, --out, "@OUT@/f.json"]
  exit: 1
  stderr: ["s.csv:3: column 'status': got 'great'", "a status word of the corner solver"]

# A row that could not be solved has empty value cells, never a made-up number.
- name: sweep_values_on_a_failed_row
  derive:
    - {from: "@FIXTURE@/sweep.csv", replace: ["left,-0.02,-0.04,0,ok,", "left,-0.02,-0.04,0,rack_beyond_travel,"], to: "@WORK@/s.csv"}
    - {from: "@FIXTURE@/sweep.json", to: "@WORK@/s.json"}
  args: [fit, --sweep, "@WORK@/s.csv", --form, eq20, --target, delta, --side, both, --out, "@OUT@/f.json"]
  exit: 1
  stderr: ["s.csv:3: column 'delta_chassis_rad'", "an empty cell on a row whose status is not ok"]

- name: sweep_incomplete_grid
  derive:
    - {from: "@FIXTURE@/sweep.csv", delete_lines: [6], to: "@WORK@/s.csv"}
    - {from: "@FIXTURE@/sweep.json", to: "@WORK@/s.json"}
  args: [fit, --sweep, "@WORK@/s.csv", --form, eq20, --target, delta, --side, both, --out, "@OUT@/f.json"]
  exit: 1
  stderr: ["sweep table @WORK@/s.csv:150: column '(rows)': got '149 rows'", "expected 150 rows: both sides at every grid point"]

- name: sweep_row_off_the_grid
  derive:
    - {from: "@FIXTURE@/sweep.csv", replace: ["left,-0.02,-0.04,0,ok,", "left,-0.02,-0.04,0.05,ok,"], to: "@WORK@/s.csv"}
    - {from: "@FIXTURE@/sweep.json", to: "@WORK@/s.json"}
  args: [fit, --sweep, "@WORK@/s.csv", --form, eq20, --target, delta, --side, both, --out, "@OUT@/f.json"]
  exit: 1
  stderr: ["s.csv:3: column 'phi_rad': got '0.05'", "a value of the table's evenly spaced grid: 0.05 is on 1 row, -0.10471975511965977 on 50"]

- name: sweep_repeated_row
  derive:
    - {from: "@FIXTURE@/sweep.csv", replace: ["left,-0.02,-0.04,0,ok,", "left,-0.02,-0.04,-0.10471975511965977,ok,"], to: "@WORK@/s.csv"}
    - {from: "@FIXTURE@/sweep.json", to: "@WORK@/s.json"}
  args: [fit, --sweep, "@WORK@/s.csv", --form, eq20, --target, delta, --side, both, --out, "@OUT@/f.json"]
  exit: 1
  stderr: ["s.csv:3: column '(row)': got 'left at r_m -0.02, z_m -0.04, phi_rad -0.10471975511965977'", "each (side, r, z, phi) once; line 2 has it too"]

- name: sweep_coordinate_of_1e308
  derive:
    - {from: "@FIXTURE@/sweep.csv", replace: ["left,-0.02,-0.04,0,ok,", "left,-0.02,-1e308,0,ok,"], to: "@WORK@/s.csv"}
    - {from: "@FIXTURE@/sweep.json", to: "@WORK@/s.json"}
  args: [fit, --sweep, "@WORK@/s.csv", --form, eq20, --target, delta, --side, both, --out, "@OUT@/f.json"]
  exit: 1
  stderr: ["s.csv:3: column 'z_m': got '-1e308'", "a grid coordinate within ±1000"]

- name: sweep_wrong_header
  derive:
    - {from: "@FIXTURE@/sweep.csv", replace: ["side,r_m,", "side,rack_m,"], to: "@WORK@/s.csv"}
    - {from: "@FIXTURE@/sweep.json", to: "@WORK@/s.json"}
  args: [fit, --sweep, "@WORK@/s.csv", --form, eq20, --target, delta, --side, both, --out, "@OUT@/f.json"]
  exit: 1
  stderr: ["s.csv:1: column '(header)': got 'side,rack_m,z_m", "expected the columns side,r_m,z_m"]

- name: sweep_empty_table
  derive:
    - {text: "", to: "@WORK@/s.csv"}
    - {from: "@FIXTURE@/sweep.json", to: "@WORK@/s.json"}
  args: [fit, --sweep, "@WORK@/s.csv", --form, eq20, --target, delta, --side, both, --out, "@OUT@/f.json"]
  exit: 1
  stderr: ["s.csv:1: column '(header)': got ''", "the header row of a steercal sweep table"]

- name: sweep_missing_sidecar
  derive:
    - {from: "@FIXTURE@/sweep.csv", to: "@WORK@/s.csv"}
  args: [fit, --sweep, "@WORK@/s.csv", --form, eq20, --target, delta, --side, both, --out, "@OUT@/f.json"]
  exit: 1
  stderr: ["--sweep '@WORK@/s.csv': its sidecar @WORK@/s.json is missing", "write both with steercal sweep"]

- name: sweep_directory
  derive:
    - {from: "@FIXTURE@/sweep.json", to: "@WORK@/s.json"}
    - {from: "@FIXTURE@/sweep.json", to: "@WORK@/s/inside.json"}
  args: [fit, --sweep, "@WORK@/s", --form, eq20, --target, delta, --side, both, --out, "@OUT@/f.json"]
  exit: 1
  stderr: ["sweep table @WORK@/s", "cannot read the file: Is a directory"]

- name: sweep_missing_table
  args: [fit, --sweep, "@WORK@/none.csv", --form, eq20, --target, delta, --side, both, --out, "@OUT@/f.json"]
  exit: 1
  stderr: ["sweep table @WORK@/none.csv", "cannot read the file: No such file or directory"]

- name: sweep_sidecar_syntax_error
  derive:
    - {from: "@FIXTURE@/sweep.csv", to: "@WORK@/s.csv"}
    - {from: "@FIXTURE@/sweep.json", replace: ["\"ok\": 150", "\"ok\": 150,"], to: "@WORK@/s.json"}
  args: [fit, --sweep, "@WORK@/s.csv", --form, eq20, --target, delta, --side, both, --out, "@OUT@/f.json"]
  exit: 1
  stderr: ["sweep sidecar file @WORK@/s.json", "s.json:61:5: JSON syntax", "expected well-formed JSON"]

- name: sweep_sidecar_wrong_schema
  derive:
    - {from: "@FIXTURE@/sweep.csv", to: "@WORK@/s.csv"}
    - {from: "@FIXTURE@/sweep.json", json: [[/schema, "\"steercal.sweep/2\""]], to: "@WORK@/s.json"}
  args: [fit, --sweep, "@WORK@/s.csv", --form, eq20, --target, delta, --side, both, --out, "@OUT@/f.json"]
  exit: 1
  stderr: ["sweep sidecar file @WORK@/s.json", "schema: got \"steercal.sweep/2\"", "expected 'steercal.sweep/1'"]

- name: sweep_sidecar_unknown_key
  derive:
    - {from: "@FIXTURE@/sweep.csv", to: "@WORK@/s.csv"}
    - {from: "@FIXTURE@/sweep.json", json: [[/tabel, "\"sweep.csv\""]], to: "@WORK@/s.json"}
  args: [fit, --sweep, "@WORK@/s.csv", --form, eq20, --target, delta, --side, both, --out, "@OUT@/f.json"]
  exit: 1
  stderr: ["s.json:80:3", "tabel: got an unknown key", "one of the keys of the top level: schema, tool"]

- name: sweep_sidecar_nested_100000_deep
  derive:
    - {from: "@FIXTURE@/sweep.csv", to: "@WORK@/s.csv"}
    - {from: "@FIXTURE@/sweep.json", generate: {nested_arrays: 100000}, json: [[/conventions/axes, "@GENERATED@"]], to: "@WORK@/s.json"}
  args: [fit, --sweep, "@WORK@/s.csv", --form, eq20, --target, delta, --side, both, --out, "@OUT@/f.json"]
  exit: 1
  timeout: 10
  stderr: ["s.json:", "conventions.axes[0][0]", "nested more than 64 deep"]

- name: sweep_sidecar_of_another_table
  derive:
    - {from: "@FIXTURE@/sweep.csv", to: "@WORK@/s.csv"}
    - {from: "@FIXTURE@/sweep.json", json: [[/table_sha256, "\"0123456789abcdef0123456789abcdef0123456789abcdef0123456789abcdef\""]], to: "@WORK@/s.json"}
  args: [fit, --sweep, "@WORK@/s.csv", --form, eq20, --target, delta, --side, both, --out, "@OUT@/f.json"]
  exit: 1
  stderr: ["sidecar @WORK@/s.json: field 'table_sha256': got 0123456789abcdef", "the digest of @WORK@/s.csv", "belongs to another table"]

- name: sweep_sidecar_grid_not_the_tables
  derive:
    - {from: "@FIXTURE@/sweep.csv", to: "@WORK@/s.csv"}
    - {from: "@FIXTURE@/sweep.json", json: [[/grid/r_m/count, "7"]], to: "@WORK@/s.json"}
  args: [fit, --sweep, "@WORK@/s.csv", --form, eq20, --target, delta, --side, both, --out, "@OUT@/f.json"]
  exit: 1
  stderr: ["sidecar @WORK@/s.json: field 'grid.r_m': got 7 values from -0.02 to 0.02", "expected the table's 5 values from -0.02 to 0.02"]

- name: sweep_sidecar_row_count_not_the_tables
  derive:
    - {from: "@FIXTURE@/sweep.csv", to: "@WORK@/s.csv"}
    - {from: "@FIXTURE@/sweep.json", json: [[/rows/total, "151"]], to: "@WORK@/s.json"}
  args: [fit, --sweep, "@WORK@/s.csv", --form, eq20, --target, delta, --side, both, --out, "@OUT@/f.json"]
  exit: 1
  stderr: ["sidecar @WORK@/s.json: field 'rows.total': got 151", "expected 150, the table's rows"]

- name: sweep_sidecar_status_counts_not_the_tables
  derive:
    - {from: "@FIXTURE@/sweep.csv", to: "@WORK@/s.csv"}
    - {from: "@FIXTURE@/sweep.json", json: [[/rows/by_status/ok, "148"], [/rows/by_status/rack_beyond_travel, "2"]], to: "@WORK@/s.json"}
  args: [fit, --sweep, "@WORK@/s.csv", --form, eq20, --target, delta, --side, both, --out, "@OUT@/f.json"]
  exit: 1
  stderr: ["sidecar @WORK@/s.json: field 'rows.by_status': got {ok: 148, rack_beyond_travel: 2}", "expected the table's {ok: 150}"]
