"""Turn the two wide digitized CSVs (two header rows) into one tidy table.

Run from the repository root: ``python data/external/low_ar_wings/tidy.py``.
The output, inverse_zimmerman_tidy.csv, is what the pipeline reads; the raw
files are kept verbatim beside it for provenance (their sha256 is in
data/datapackage.json).
"""
import csv
from pathlib import Path

HERE = Path(__file__).parent


def main():
    rows = []
    for coef in ["CL", "CD"]:
        with open(HERE / f"inverse_zimmerman_{coef}.csv") as f:
            table = list(csv.reader(f))
        head = table[0]
        for j in range(0, len(head), 2):
            ar = float(head[j].replace("AR", "").replace("=", "").strip())
            for row in table[2:]:
                if j + 1 < len(row) and row[j].strip() and row[j + 1].strip():
                    rows.append((ar, coef, float(row[j]), float(row[j + 1])))
    rows.sort(key=lambda t: (t[1], t[0], t[2]))
    with open(HERE / "inverse_zimmerman_tidy.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["aspect_ratio", "coefficient", "alpha_deg", "value"])
        for t in rows:
            w.writerow([t[0], t[1], repr(t[2]), repr(t[3])])


if __name__ == "__main__":
    main()
