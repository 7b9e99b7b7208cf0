# Example: generic linear vehicles beside the paper vehicles (docs/generic_vehicles.md).
# Run with:  snakemake --cores 2 --configfile config/generic_example.yaml
# (merged over config/config.yaml; the generic vehicles then appear in the report)
vehicles: [vertigo, ducted, demo, demo_imperial, toy_ab]

generic_vehicles:
  demo:                                   # results/demo/...; letters, digits, _ ; not vertigo/ducted
    kind: derivatives
    file: data/generic/demo_derivatives.csv
    mass:       {value: 4.0,  unit: kg,     source: assumed, note: "illustrative example vehicle"}
    Iy:         {value: 0.5,  unit: kg m2,  source: assumed}
    u_trim:     {value: 12.0, unit: m s-1,  source: assumed, note: "body-axis trim velocity"}
    w_trim:     {value: 1.5,  unit: m s-1,  source: assumed}
    theta_trim: {value: 7.0,  unit: degree, source: assumed, note: "trim pitch; also the sweep coordinate"}
    g:          {value: 9.81, unit: m s-2,  source: assumed}
    lqr:
      Q_diag: {u: 1.0, w: 1.0, q: 4.0, theta: 100.0}
      R_diag: {dT: 0.04, de: 4.0}
      source: assumed
      note: "Bryson's rule weights (du = dw = 1 m/s, dq = 0.5 rad/s, dtheta = 0.1 rad, dT = 5 N, d(de) = 0.5 rad)"
  demo_imperial:                          # the same vehicle in US customary units: states stay in ft s-1
    kind: derivatives
    file: data/generic/demo_imperial.csv
    mass:       {value: 0.27408706342716704, unit: slug,    source: assumed, note: "4 kg"}
    Iy:         {value: 0.3687810746386327,  unit: slug ft2, source: assumed, note: "0.5 kg m2"}
    u_trim:     {value: 39.370078740157474,  unit: ft s-1,  source: assumed, note: "12 m/s"}
    w_trim:     {value: 4.921259842519684,   unit: ft s-1,  source: assumed, note: "1.5 m/s"}
    theta_trim: {value: 7.0,                 unit: degree,  source: assumed}
    g:          {value: 32.18503937007874,   unit: ft s-2,  source: assumed, note: "9.81 m/s2"}
  toy_ab:
    kind: matrices
    file: data/generic/toy_ab.csv
    theta_trim: {value: 0.0, unit: degree, source: assumed, note: "labels the single sweep point"}
    lqr: {Q_diag: [1.0, 1.0], R_diag: [1.0], source: assumed, note: "unit weights"}
