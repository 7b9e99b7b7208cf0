# Provenance of every file of the data package. tools/build_datapackage.py turns
# this into data/datapackage.json (Table Schema inferred by frictionless, sha256
# computed). Add one entry per file; paths are relative to data/.
resources:
  - path: external/low_ar_wings/inverse_zimmerman_CL.csv
    title: Inverse-Zimmerman flat-plate wings, lift coefficient vs angle of attack (raw digitized, wide)
    tabular: false
    sources:
      - title: "GuidodiPasquo/AeroVECTOR, '2 - Tests/Wind Tunnel Data/' (digitized); planforms of Torres & Mueller, AIAA J. 42(5), 2004"
    description: Copied verbatim from shared/external/low_ar_wings. Coefficients on wing planform area. Digitizing error about +-0.3 deg, +-0.01.
  - path: external/low_ar_wings/inverse_zimmerman_CD.csv
    title: Inverse-Zimmerman flat-plate wings, drag coefficient vs angle of attack (raw digitized, wide)
    tabular: false
    sources:
      - title: "GuidodiPasquo/AeroVECTOR, '2 - Tests/Wind Tunnel Data/' (digitized); planforms of Torres & Mueller, AIAA J. 42(5), 2004"
    description: Copied verbatim from shared/external/low_ar_wings. Coefficients on wing planform area.
  - path: external/low_ar_wings/inverse_zimmerman_tidy.csv
    title: Inverse-Zimmerman wings, CL and CD vs alpha, tidy (one point a row)
    tabular: true
    sources:
      - title: "derived from the two raw files above by data/external/low_ar_wings/tidy.py"
    description: "Columns aspect_ratio (-), coefficient (CL|CD), alpha_deg (degree), value (-). Wing planform reference area."
