"""Run Snakemake on the study after the checks Snakemake itself makes too late (issue 22).

    python tools/run.py --cores 2 [any snakemake argument ...]

Same arguments as ``snakemake``; before handing over to ``python -m snakemake`` it checks

* every ``--configfile`` / ``--configfiles`` file: YTE templating (``__use_yte__: true``) is
  refused unless ``VTOLSTUDY_ALLOW_YTE=1``. Snakemake evaluates a ``--configfile``'s
  ?-expressions while it reads its command line, before the Snakefile (and so the project's own
  check) runs: only a check before Snakemake starts keeps them from running. The file's size
  and YAML aliases are bounded by the same check (vtolstudy.configcheck.load_yaml);
* ``--profile DIR`` / ``--executor NAME``: the executor plugin the profile names is installed,
  else one line says which package to install (Snakemake prints its argparse usage instead);
* ``--config KEY=VALUE``: a top-level key (a dotted one gives a traceback in Snakemake's parser).

``vtolstudy run ARGS`` runs this launcher (vtolstudy_cli), so every entry point checks the same.

Exit status 2 with one ``ERROR:`` line on a refusal; else Snakemake's own exit status.
"""
from __future__ import annotations

import importlib.util
import os
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from vtolstudy.configcheck import ConfigError, load_yaml  # noqa: E402
from vtolstudy.configcheck.bounds import YTE_OPT_IN, check_no_yte  # noqa: E402

#: executor name -> (module, package) of its Snakemake plugin
EXECUTORS = {"slurm": ("snakemake_executor_plugin_slurm", "snakemake-executor-plugin-slurm"),
             "cluster-generic": ("snakemake_executor_plugin_cluster_generic", "snakemake-executor-plugin-cluster-generic")}


def option_values(argv: list[str], *names: str) -> list[str]:
    """Values of options taking one or more arguments (``--configfile a b``, ``--configfile=a``)."""
    out, i = [], 0
    while i < len(argv):
        a = argv[i]
        key, eq, val = a.partition("=")
        if key in names:
            if eq:
                out.append(val)
            else:
                i += 1
                while i < len(argv) and not argv[i].startswith("-"):
                    out.append(argv[i])
                    i += 1
                continue
        i += 1
    return out


def _profile_executor(profile: str) -> str | None:
    p = Path(profile)
    if not p.is_dir():
        p = ROOT / profile
    cfg = p / "config.yaml"
    if not cfg.is_file():
        return None
    try:
        data = load_yaml(cfg.read_text(encoding="utf-8"), str(cfg))
    except (ConfigError, OSError, UnicodeDecodeError):
        return None                    # Snakemake names a broken profile itself
    ex = data.get("executor")
    return str(ex) if ex else None


def check(argv: list[str], environ=os.environ) -> str | None:
    """The first refusal (one line) for these snakemake arguments, or None."""
    opted_in = environ.get(YTE_OPT_IN) == "1"
    for f in option_values(argv, "--configfile", "--configfiles"):
        try:
            text = Path(f).read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError) as e:
            return f"{f} cannot be read as a config file ({e.__class__.__name__}: {e})"
        try:
            check_no_yte(load_yaml(text, f), f, opted_in)
        except ConfigError as e:
            return str(e)
    for item in option_values(argv, "--config", "-C"):
        key = item.split("=", 1)[0]
        if "=" not in item or not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", key):
            return (f"--config {item}: Snakemake's --config takes KEY=VALUE with a top-level key (e.g. "
                    f"vehicles=[vertigo]); a nested key such as {key or 'a.b'} goes in a config file: "
                    f"--configfile FILE holding it as YAML (vertigo: {{trim: {{V_step: 0.25}}}})")
    executors = option_values(argv, "--executor", "-e") + \
        [e for e in map(_profile_executor, option_values(argv, "--profile")) if e]
    for ex in executors:
        mod, pkg = EXECUTORS.get(ex, (f"snakemake_executor_plugin_{ex.replace('-', '_')}",
                                      f"snakemake-executor-plugin-{ex}"))
        if ex not in ("local", "dryrun", "touch") and importlib.util.find_spec(mod) is None:
            return (f"the executor '{ex}' needs the Snakemake plugin {pkg}, which is not installed: "
                    f"pip install {pkg} (or run without the profile: --cores 2)")
    return None


def main(argv: list[str]) -> int:
    msg = check(argv)
    if msg:
        sys.stderr.write(f"ERROR: {msg}\n")
        return 2
    os.execv(sys.executable, [sys.executable, "-m", "snakemake", *argv])
    return 0  # not reached


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
