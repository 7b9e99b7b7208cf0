# Generic modal analysis and LQR design for every vehicle that has a linear model
# results/{vehicle}/linear.nc (A (sweep, state, state_in), B (sweep, state, input)).
# Config slices: config[vehicle]["modes"] (optional) and config[vehicle]["lqr"].


def _vehicle_block(vehicle, key, required=True):
    """config[vehicle][key] (paper vehicles) or config.generic_vehicles[vehicle][key];
    a clear message when the vehicle or the block is missing."""
    generic = config.get("generic_vehicles", None) or {}
    if vehicle in ("vertigo", "ducted") and isinstance(config.get(vehicle), dict):
        block, where = config[vehicle], vehicle
    elif vehicle in generic:
        block, where = generic[vehicle], f"generic_vehicles.{vehicle}"
    else:
        raise ValueError(f"config has no block '{vehicle}' (neither a paper vehicle nor an entry of generic_vehicles)")
    if key not in block:
        if required:
            raise ValueError(f"config {where}.{key} is missing (needed by rule {key} for results/{vehicle}/)")
        return {}
    return block[key]


rule modes:
    input:
        "results/{vehicle}/linear.nc",
    output:
        "results/{vehicle}/modes.nc",
    params:
        spec=lambda w: _vehicle_block(w.vehicle, "modes", required=False),
    wildcard_constraints:
        vehicle="[A-Za-z0-9_]+",
    log:
        "logs/{vehicle}/modes.log",
    benchmark:
        "benchmarks/out/{vehicle}_modes.tsv"
    script:
        "../scripts/modes.py"


rule lqr:
    input:
        "results/{vehicle}/linear.nc",
    output:
        "results/{vehicle}/lqr.nc",
    params:
        spec=lambda w: _vehicle_block(w.vehicle, "lqr"),
    wildcard_constraints:
        vehicle="[A-Za-z0-9_]+",
    log:
        "logs/{vehicle}/lqr.log",
    benchmark:
        "benchmarks/out/{vehicle}_lqr.tsv"
    script:
        "../scripts/lqr.py"
