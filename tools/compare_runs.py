"""Compare two recorded runs, or a recorded run with the current results.

    python tools/compare_runs.py [A] [B] [--out DIR] [--top N] [--history DIR] [--results DIR]
                                 [--config FILE]

A and B are snapshot ids of results/history/: a folder name (``0003_ab12cd34ef56``), its
sequence number (``3``), ``latest``, ``previous``, or ``current`` (results/ as it is now, with
the config file as it is now, resolved against the schema, and the artifact files the other
side recorded).  Defaults: ``previous latest``.
Prints the tables of the report section "Since the previous run" (config keys changed, rules
rerun, headline counts, claims whose status changed, value changes, largest relative change
first) and, with ``--out DIR``, writes each as DIR/<table>.csv (config, rules, headline, flips,
moves: every moved value).  The comparison is vtolstudy.claims.history.compare (pure); this
file only reads folders and prints.  Exit status 0; 2 on a bad id or an unreadable snapshot.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import pandas as pd  # noqa: E402

from report import history as RH  # noqa: E402
from vtolstudy.claims import history as H  # noqa: E402
from vtolstudy.claims.content import neutral_frame  # noqa: E402  (no cell a spreadsheet would run)

TITLES = {"config": "Config keys changed", "rules": "Rules rerun", "headline": "Headline counts changed",
          "flips": "Claims whose status changed", "moves": "Value changes (largest relative change first)",
          "bands": "Uncertainty bands that moved (95 %)",
          "outputs": "Stage outputs that moved (every artifact, claims or not; largest relative change first)"}
SHOWN = {"config": ["key", "old", "new", "unit"], "rules": ["rule", "why", "outputs"],
         "headline": ["vehicle", "role", "count", "old", "new"],
         "flips": ["claim_id", "role", "quantity", "unit", "published", "tolerance", "old_value", "new_value",
                   "old_status", "new_status"],
         "moves": ["claim_id", "quantity", "unit", "old_value", "new_value", "change", "rel_change", "new_status"],
         "bands": ["claim_id", "quantity", "unit", "published", "old_q025", "old_q975", "new_q025", "new_q975"],
         "outputs": ["rule", "output", "unit", "old", "new", "change", "rel_change"]}


def resolved_config(path: Path, schema: Path) -> dict:
    """The config file as the workflow resolves it: the strict config layer (vtolstudy.configcheck:
    the schema's defaults filled in, units converted to each key's unit, so 1600 g and 1.6 kg are
    the same config)."""
    import yaml

    from vtolstudy.configcheck import ConfigError, check_config, load_yaml

    try:
        cfg, _ = check_config(load_yaml(path.read_text(encoding="utf-8"), str(path)),
                              yaml.safe_load(schema.read_text(encoding="utf-8")))
    except (ConfigError, OSError, UnicodeDecodeError, yaml.YAMLError) as e:  # one line naming the file
        raise ValueError(f"{path}: cannot resolve the config of 'current': {str(e).splitlines()[0]}") from None
    return json.loads(json.dumps(cfg, default=str))


def load(token: str, history: Path, results: Path, config: Path, like: H.Snapshot | None = None) -> H.Snapshot:
    """Snapshot ``token``; ``current`` records the artifact files of ``like`` (the other side)."""
    if token == "current":
        return RH.current_snapshot(results, resolved_config(config, ROOT / "workflow/schemas/config.schema.yaml"),
                                   commit="working tree", paths=sorted(like.artifacts) if like else None)
    return RH.read_snapshot(history / H.resolve_id(RH.history_ids(history), token))


def _short(x, n: int = 48):
    s = str(x)
    return s if len(s) <= n else s[:n - 1] + "…"


def render(c: H.Comparison, top: int) -> str:
    lines = [f"{c.old_id} (commit {c.old_commit}) -> {c.new_id} (commit {c.new_commit})"]
    if "current" in (c.old_id, c.new_id):
        lines.append("current = results/ as it is now, with the config file as it is now (an edit not yet run "
                     "shows as a config change)")
    if c.unchanged:
        lines.append("no difference: same config, same outputs, same verdicts")
    for name, table in c.tables().items():
        lines.append("")
        lines.append(f"{TITLES[name]}: {len(table)}")
        if table.empty:
            continue
        shown = table[[k for k in SHOWN[name] if k in table.columns]]
        if name in ("moves", "outputs") and len(shown) > top:
            shown = shown.head(top)
            lines.append(f"(the {top} largest; --out writes all {len(table)})")
        shown = shown.apply(lambda col: col.map(_short) if pd.api.types.is_object_dtype(col)
                            or pd.api.types.is_string_dtype(col) else col)
        with pd.option_context("display.width", 200, "display.max_columns", 20):
            lines.append(shown.to_string(index=False))
    return "\n".join(lines)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("a", nargs="?", default="previous", help="older run (default: previous)")
    ap.add_argument("b", nargs="?", default="latest", help="newer run (default: latest)")
    ap.add_argument("--out", type=Path, help="write one CSV per table here (config, rules, headline, flips, moves, bands, outputs)")
    ap.add_argument("--top", type=int, default=15, help="value changes printed (default 15)")
    # defaults: the project's folders, wherever the tool is started from (issue 31, case N26b)
    ap.add_argument("--history", type=Path, default=ROOT / "results/history")
    ap.add_argument("--results", type=Path, default=ROOT / "results")
    ap.add_argument("--config", type=Path, default=ROOT / "config/config.yaml", help="config of 'current'")
    args = ap.parse_args(argv)
    try:
        if args.a == "current" and args.b != "current":
            new = load(args.b, args.history, args.results, args.config)
            old = load(args.a, args.history, args.results, args.config, like=new)
        else:
            old = load(args.a, args.history, args.results, args.config)
            new = load(args.b, args.history, args.results, args.config, like=old)
    except ValueError as e:
        print(f"compare_runs: {e}", file=sys.stderr)
        return 2
    c = H.compare(old, new)
    print(render(c, args.top))
    if args.out is not None:
        args.out.mkdir(parents=True, exist_ok=True)
        for name, table in c.tables().items():
            neutral_frame(table).to_csv(args.out / f"{name}.csv", index=False, float_format="%.10g")
        print(f"\nwrote {', '.join(f'{n}.csv' for n in c.tables())} to {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
