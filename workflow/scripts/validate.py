"""validate: join the computed quantities to every published claim -> results/validation.csv.

Inputs (named): claims (one CSV per enabled vehicle), errata (idem), artifacts (netCDF).
Params: vehicles (enabled, in order); optional variant (the model variant, column `variant`;
default "default") and aliases ({path: artifact name}, for a variant's artifacts, which live under
results/vertigo/variants/<name>/ but are read by the extractors as "vertigo/<stage>").  The claim -> quantity mapping lives in
vtolstudy.<vehicle>.extract.EXTRACTORS; the status logic in vtolstudy.claims.verdict.
"""
import importlib
import os
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
import _common  # noqa: E402
import _batch  # noqa: E402

import pandas as pd  # noqa: E402
import xarray as xr  # noqa: E402

from vtolstudy.claims import verdict as V  # noqa: E402


def read_table(path, columns, what):
    try:
        df = pd.read_csv(path, dtype={"claim_id": str, "erratum_id": str}, keep_default_na=False,
                         na_values=[""])
    except Exception as e:  # unreadable CSV: say which file
        _common.fail(f"{path}: cannot read the {what} table: {e}")
    missing = [c for c in columns if c not in df.columns]
    if missing:
        _common.fail(f"{path}: missing column(s) {missing}; the {what} table needs {list(columns)}")
    return df


_LOADED = {}


def main(snakemake):
    """One job, every artifact of the stage (issue 27): the body below once per item of params.batch."""
    log = _common.setup_log(snakemake)
    for job in _batch.jobs(snakemake, log):
        if getattr(job, "variant", None) == "ablation":  # the last item: the ablation table of the tables just written
            import variants_ablation

            variants_ablation.one(job, log)
        else:
            one(job, log)


def one(snakemake, log):
    """One artifact: ``snakemake`` is the item's stand-in (workflow/scripts/_batch.py)."""
    vehicles = list(snakemake.params.vehicles)
    claims_files = list(snakemake.input.claims)
    errata_files = list(snakemake.input.errata)
    if len(claims_files) != len(vehicles) or len(errata_files) != len(vehicles):
        _common.fail(f"validate: expected one claims and one errata file per vehicle {vehicles}")

    variant = str(getattr(snakemake.params, "variant", "default"))
    aliases = dict(getattr(snakemake.params, "aliases", None) or {})
    artifacts = {}
    for p in sorted(snakemake.input.artifacts):
        name = aliases.get(p, f"{Path(p).parent.name}/{Path(p).stem}")
        if Path(p).is_file():
            if p not in _LOADED:   # the variants share the default's upstream artifacts: read once per job
                with xr.open_dataset(p, engine="netcdf4") as ds:
                    _LOADED[p] = ds.load()
            artifacts[name] = _LOADED[p]
        else:
            log.warning("artifact %s (%s) is absent; claims that need it will be 'not reproducible'", name, p)
            artifacts[name] = None

    frames = []
    for vehicle, cpath, epath in zip(vehicles, claims_files, errata_files):
        claims = read_table(cpath, V.CLAIM_COLUMNS, "claims")
        errata = read_table(epath, V.ERRATA_COLUMNS, "errata")
        try:
            module = importlib.import_module(f"vtolstudy.{vehicle}.extract")
        except ImportError as e:
            _common.fail(f"vtolstudy.{vehicle}.extract cannot be imported ({e}); it must define EXTRACTORS "
                         f"for the claims of {cpath}")
        extractors = getattr(module, "EXTRACTORS", None)
        if not isinstance(extractors, dict):
            _common.fail(f"vtolstudy.{vehicle}.extract.EXTRACTORS must be a dict {{claim_id: callable}}")
        orphans = V.orphan_extractors(claims, extractors)
        if orphans:
            log.warning("%s: extractor(s) %s match no claim of %s", vehicle, orphans, cpath)
        try:
            extracted = V.run_extractors({k: f for k, f in extractors.items() if k not in orphans}, artifacts)
            causes = dict(getattr(module, "CAUSES", None) or {})
            dyn = getattr(module, "dynamic_causes", None)   # causes computed from this run's artifacts
            for cid, text in (dyn(artifacts, claims) if dyn else {}).items():
                causes[cid] = f"{causes[cid]}; {text}" if cid in causes else text
            table = V.join(claims, extracted, errata=errata,
                           vehicle_of={str(c): vehicle for c in claims["claim_id"]}, causes=causes or None)
        except (ValueError, RuntimeError) as e:
            _common.fail(f"{cpath}: {e}")
        counts = V.summary(table)
        log.info("%s: %s; roles %s", vehicle, counts["text"], counts["roles"])
        frames.append(table)

    out = pd.concat(frames, ignore_index=True) if frames else pd.DataFrame(columns=list(V.VALIDATION_COLUMNS))
    out["variant"] = variant  # the model variant (issue 10); the headline counts 'default' only
    uq = [p for p in getattr(snakemake.input, "uq", []) if Path(p).is_file()]
    if uq:  # uncertainty bands of the claims the propagation covers (vtolstudy.vertigo.uq_claims)
        with xr.open_dataset(uq[0], engine="netcdf4") as prop:
            ids = [str(c) for c in prop["claim"].values]
            q = prop["claim_q"].sel(quantile=[0.025, 0.5, 0.975]).values
        out = V.add_uncertainty_bands(out, ids, q)
        log.info("uncertainty bands for %d claims from %s", int(out["q50"].notna().sum()), uq[0])
    dup = out["claim_id"][out["claim_id"].duplicated()].tolist()
    if dup:
        _common.fail(f"claim id(s) {sorted(set(dup))} appear in more than one claims file; ids must be unique")
    path = Path(snakemake.output[0])
    _common.write_csv(out, path, float_format="%.10g")   # formula-like text cells neutralised
    log.info("wrote %s (%d claims)", path, len(out))


main(snakemake)  # noqa: F821
