# Helpers shared by all rule files.  No physics here.
from pathlib import Path
import json as _json
import hashlib as _hashlib



def slice_of(*keys):
    """Return the config sub-tree at ``keys`` (a plain, JSON-serialisable value).

    Rules pass it through ``params:`` so that Snakemake's params trigger reruns
    exactly the rules whose slice changed.
    """
    node = config
    for k in keys:
        node = node[k]
    return node


def values_of(tagged):
    """{name: {value: x, ...}} -> {name: x} for tagged parameter blocks."""
    return {k: (v["value"] if isinstance(v, dict) and "value" in v else v) for k, v in tagged.items()}


def vertigo_model(vcfg, dynamic=True):
    """The Vertigo model options of a vertigo config block (see vtolstudy.vertigo.params.MODEL_OPTIONS):
    normal_force_law and elevon_lift (every stage), hub_pitch_rate (the dynamic stages only: it
    changes no equilibrium, so trim and identify_propulsion do not rerun when it changes)."""
    out = {"normal_force_law": vcfg["propulsion"].get("normal_force_law", "kN_momentum"),
           "elevon_lift": vcfg["aero"].get("elevon_lift", True)}
    if dynamic:
        out["hub_pitch_rate"] = vcfg["propulsion"].get("hub_pitch_rate", False)
    return out


def enabled(vehicle):
    return vehicle in config.get("vehicles", [])


def all_targets():
    """Everything `snakemake --cores 2` builds: the report and the artifacts it reads."""
    targets = ["results/validation.csv", "report/report.html", "report/report.pdf"]
    return targets


def datapackage_files():
    """Paths of every resource listed in data/datapackage.json (sorted)."""
    with open("data/datapackage.json") as f:
        pkg = _json.load(f)
    return sorted("data/" + r["path"] for r in pkg["resources"])


def datapackage_path(name):
    """Path of the data-package resource called ``name`` (fails naming it if absent)."""
    with open("data/datapackage.json") as f:
        pkg = _json.load(f)
    for r in pkg["resources"]:
        if r["name"] == name:
            return "data/" + r["path"]
    raise ValueError(f"data/datapackage.json has no resource named '{name}'")
