"""linear_generic: a generic linear vehicle (config generic_vehicles.<name>) from a derivative or
matrix table -> results/<name>/linear.nc."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
import _common  # noqa: E402
import pandas as pd  # noqa: E402

from vtolstudy.linear.vehicle import generic_linear  # noqa: E402


def main(snakemake):
    log = _common.setup_log(snakemake)
    name = snakemake.wildcards.gvehicle
    entry = dict(snakemake.params.entry)
    try:
        table = pd.read_csv(snakemake.input.table)
    except Exception as exc:  # unreadable CSV: name the file
        _common.fail(f"generic_vehicles.{name}.file {snakemake.input.table}: cannot be read as CSV ({exc})")
    try:
        ds = generic_linear(name, entry, table)
    except ValueError as exc:
        _common.fail(str(exc))
    ds.attrs.update({"kind": entry["kind"], "table": str(snakemake.input.table)})
    log.info("%s (%s): %d states, %d inputs", name, entry["kind"], ds.sizes["state"], ds.sizes.get("input", 0))
    _common.write_nc(ds, snakemake.output[0], _common.provenance(snakemake, f"{name}: generic linear model", name, entry))


main(snakemake)  # noqa: F821
