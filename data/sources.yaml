# Provenance of every file of the data package. tools/build_datapackage.py turns
# this into data/datapackage.json (Table Schema inferred by frictionless, sha256
# computed). Add one entry per file; paths are relative to data/. A file whose
# header spans several rows says `header_rows: N`: its dialect skips them
# (commentRows) and the schema names its columns from them (the label row by row).
resources:
  - path: external/low_ar_wings/inverse_zimmerman_CL.csv
    title: Inverse-Zimmerman flat-plate wings, lift coefficient vs angle of attack (raw digitized, wide)
    tabular: true
    header_rows: 2
    sources:
      - title: "GuidodiPasquo/AeroVECTOR, '2 - Tests/Wind Tunnel Data/' (digitized); planforms of Torres & Mueller, AIAA J. 42(5), 2004"
    description: Copied verbatim from the low-aspect-ratio wing data set described in data/external/low_ar_wings/README.md. Coefficients on wing planform area. Digitizing error about +-0.3 deg, +-0.01.
  - path: external/low_ar_wings/inverse_zimmerman_CD.csv
    title: Inverse-Zimmerman flat-plate wings, drag coefficient vs angle of attack (raw digitized, wide)
    tabular: true
    header_rows: 2
    sources:
      - title: "GuidodiPasquo/AeroVECTOR, '2 - Tests/Wind Tunnel Data/' (digitized); planforms of Torres & Mueller, AIAA J. 42(5), 2004"
    description: Copied verbatim from the low-aspect-ratio wing data set described in data/external/low_ar_wings/README.md. Coefficients on wing planform area.
  - path: external/low_ar_wings/inverse_zimmerman_tidy.csv
    title: Inverse-Zimmerman wings, CL and CD vs alpha, tidy (one point a row)
    tabular: true
    sources:
      - title: "derived from the two raw files above by data/external/low_ar_wings/tidy.py"
    description: "Columns aspect_ratio (-), coefficient (CL|CD), alpha_deg (degree), value (-). Wing planform reference area."
  - path: published/claims_vertigo.csv
    title: Published quantitative claims of the Vertigo paper (seed 001), one row per claim, with role and tolerance
    tabular: true
    sources:
      - title: "Bataille, Moschetta, Poinsot, Berard, Piquereau, 'Development of a VTOL mini UAV for multi-tasking missions' (ISAE/ONERA); seed file 001_bd6a073d72f04a84.txt"
    description: "Columns claim_id, paper, location, quantity, condition, value, unit, kind (quantitative|qualitative|structural), role (calibration|validation|audit|setting|cross-check), tolerance (absolute, in unit), tolerance_reason, figure, figure_panel, figure_x, note. Transcribed by hand from the paper; qualitative claims encoded as booleans or sweep fractions. Format and tolerance policy in data/published/README.md."
  - path: published/errata_vertigo.csv
    title: Errata of the Vertigo paper (seed 001), what cannot be right as printed, with evidence
    tabular: true
    sources:
      - title: "derived from seed file 001_bd6a073d72f04a84.txt (dimensions, arithmetic with the paper's own numbers, cross-references)"
    description: "Columns erratum_id, paper, location, printed, corrected, evidence, disputes (the claim ids whose printed value the erratum proves wrong). Format in data/published/README.md."
  - path: ducted/table1_parameters.csv
    title: Ducted-fan VTOL paper, Table 1 (lift fan and thrust duct parameters), transcribed
    tabular: true
    sources:
      - title: "seed paper 000_27c1057f1b7fbc65.txt, 'Longitudinal stability of ducted VTOL fixed-wing drones', Table 1"
    description: "Columns component (fan|duct), parameter, value, unit, printed (the table cell as printed). Diameter in mm, pitch at the blade root in degree, Cla in rad-1, eta at hover."
  - path: ducted/table2_derivatives.csv
    title: Ducted-fan VTOL paper, Table 2 (hover stability derivatives), transcribed in the derivatives form
    tabular: true
    sources:
      - title: "seed paper 000_27c1057f1b7fbc65.txt, Table 2 ('Value (SI units)')"
    description: "Columns force (Fx|Fz|My), variable (u|w|q), value, unit (SI as the paper states), printed (the table's label). The generic derivatives form of docs/generic_vehicles.md."
  - path: ducted/table3_transition_trim.csv
    title: Ducted-fan VTOL paper, Table 3 (transition trim at pitch 5 deg), transcribed
    tabular: true
    sources:
      - title: "seed paper 000_27c1057f1b7fbc65.txt, Table 3"
    description: "Columns V (m/s), T_fan (N), T_duct (N), theta_duct (degree). Published values: used only by the audit rule."
  - path: ducted/table4_transition_eigenvalues.csv
    title: Ducted-fan VTOL paper, Table 4 (dominant transition eigenvalues), transcribed
    tabular: true
    sources:
      - title: "seed paper 000_27c1057f1b7fbc65.txt, Table 4"
    description: "Columns V (m/s), real_root, pair_real, pair_imag (rad/s; the pair is pair_real +- i pair_imag). Published values: used only by the audit rule."
  - path: ducted/hover_eigenvalues.csv
    title: Ducted-fan VTOL paper, hover eigenvalues at zero pitch, transcribed
    tabular: true
    sources:
      - title: "seed paper 000_27c1057f1b7fbc65.txt, section 'Hover Stability' (lambda_1..lambda_4)"
    description: "Columns index, real, imag (rad/s), printed. Published values, not read by the pipeline (the same numbers are claims D000-HOV-EIG*); kept as the transcription record."
  - path: published/claims_ducted.csv
    title: Published quantitative claims of the ducted-fan VTOL paper (seed 000), one row per claim, with role and tolerance
    tabular: true
    sources:
      - title: "seed file 000_27c1057f1b7fbc65.txt, 'Longitudinal stability of ducted VTOL fixed-wing drones' (Tables 2-4 and the text)"
    description: "Columns claim_id, paper, location, quantity, condition, value, unit, kind (quantitative|qualitative|structural), role (calibration|validation|audit|setting|cross-check), tolerance (absolute, in unit), tolerance_reason, figure, figure_panel, figure_x, note. Format and tolerance policy in data/published/README.md."
  - path: published/errata_ducted.csv
    title: Errata of the ducted-fan VTOL paper (seed 000), what cannot be right as printed, with evidence
    tabular: true
    sources:
      - title: "derived from seed file 000_27c1057f1b7fbc65.txt (dimensions, signs, arithmetic with the paper's own numbers); evidence computed in results/ducted/audit.nc"
    description: "Columns erratum_id, paper, location, printed, corrected, evidence, disputes (the claim ids whose printed value the erratum proves wrong). Format in data/published/README.md."
  - path: generic/demo_derivatives.csv
    title: Example generic vehicle (derivatives form, SI) of docs/generic_vehicles.md
    tabular: true
    sources:
      - title: "illustrative numbers written for the documentation (not from a paper); config/generic_example.yaml"
    description: "Columns force (Fx|Fz|My), variable (u|w|q or a control input), value, unit. Dimensional stability and control derivatives of a small VTOL-like vehicle in SI units."
  - path: generic/demo_imperial.csv
    title: The same example vehicle in US customary units (lbf, ft, slug)
    tabular: true
    sources:
      - title: "derived from generic/demo_derivatives.csv by exact unit conversion (1 lbf = 4.4482216152605 N, 1 ft = 0.3048 m); the thrust input dT in lbf"
    description: "Columns force, variable, value, unit. Same open-loop eigenvalues as the SI table (tested)."
  - path: generic/toy_ab.csv
    title: Example generic vehicle (matrices form) of docs/generic_vehicles.md
    tabular: true
    sources:
      - title: "illustrative 2-state system written for the documentation (eigenvalues -0.75 +- 1.98j)"
    description: "Columns matrix (A|B), row, col, value; time in s."
