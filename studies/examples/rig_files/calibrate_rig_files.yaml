# Calibration from bench files as a damper test rig writes them (SYNTHETIC data: make_rig_files.py).
# Run: workbench run studies/examples/rig_files/calibrate_rig_files.yaml
#
# One file per test, metadata above the header, ';' and a decimal comma, time in s, displacement in mm,
# force in kN with compression positive. The units come from the headers' brackets; the separator, the
# decimal mark, the header line and the encoding are detected (each can be stated: delimiter, decimal,
# header_row, encoding); the temperature, amplitude and frequency come from each file's metadata.
# calibrate_si.yaml reads the same tests from the workbench's SI file and gives the same estimates.
kind: calibrate
name: rig_files_calibrate
description: f_c and Cd1 from two rig files (+-12 mm at 0.1 and 0.2 m/s), read with their units and signs.
design:
  base: J6H36-02-00
data:
  files: "run*.csv"              # a glob or a list; one test per file, named by the file (or test_id:)
  columns:                       # the files' headers: units from the brackets, or {header: ..., unit: ...}
    time: "Time [s]"
    displacement: "Disp [mm]"
    force: "Force [kN]"
  sign:
    extension: positive          # the displacement grows as the damper extends
    force: compression positive  # the rig's load cell; the workbench's convention is tension positive
parameters:
  f_c: {}
  Cd1: {}
max_step_s: 2.0e-4
known_truth: {f_c: 65.0, Cd1: 0.70}  # the values the synthetic data were made with (report only)
