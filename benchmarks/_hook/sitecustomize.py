"""Import-time hook of benchmarks/bench_pipeline.py (active only when VTOLBENCH_IMPORT_DIR is set).

Times every outermost module load (``importlib._bootstrap._find_and_load``, the call that
``-X importtime`` also brackets), wherever it happens (module level or inside a function), and at
exit writes one JSON record per Python process (a Snakemake job: its rule and wildcards; else
rule null and argv, e.g. Snakemake itself): import CPU and wall time, and the
process's total CPU and wall time.  Not used by the pipeline itself.
"""
import os

if os.environ.get("VTOLBENCH_IMPORT_DIR"):
    import atexit
    import importlib._bootstrap as _bootstrap
    import sys
    import time

    _t0_wall = time.perf_counter()
    _state = {"depth": 0, "cpu": 0.0, "wall": 0.0}
    _find_and_load = _bootstrap._find_and_load

    def _timed_find_and_load(name, import_):
        if _state["depth"]:
            return _find_and_load(name, import_)
        _state["depth"] = 1
        c, w = time.process_time(), time.perf_counter()
        try:
            return _find_and_load(name, import_)
        finally:
            _state["cpu"] += time.process_time() - c
            _state["wall"] += time.perf_counter() - w
            _state["depth"] = 0

    _bootstrap._find_and_load = _timed_find_and_load

    def _dump():
        import json

        smk = getattr(sys.modules.get("__main__"), "snakemake", None)
        job = smk is not None and hasattr(smk, "rule")    # a Snakemake script job, else Snakemake itself
        rec = {"rule": smk.rule if job else None, "argv": list(sys.argv[:3]),
               "wildcards": {k: str(v) for k, v in dict(smk.wildcards).items()} if job else {},
               "import_cpu_s": _state["cpu"], "import_wall_s": _state["wall"],
               "cpu_s": time.process_time(), "wall_s": time.perf_counter() - _t0_wall,
               "modules": sorted(m for m in sys.modules if "." not in m)}
        path = os.path.join(os.environ["VTOLBENCH_IMPORT_DIR"], f"{os.getpid()}.json")
        with open(path, "w") as f:
            json.dump(rec, f)

    atexit.register(_dump)
