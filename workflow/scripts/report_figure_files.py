"""report_figure_files: one vehicle's report figures as PNG files, for `snakemake --report`.

Input: results/report/figures_<vehicle>.json (report_figures: each figure a base64 PNG in ``src``).
Output: a directory results/report/figures/<vehicle>/ with <figure id>.png (the same bytes the HTML and
the PDF embed), flagged report() in workflow/rules/snakemake_report.smk.
"""
import base64
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
import _common  # noqa: E402

PREFIX = "data:image/png;base64,"


def main(snakemake):
    log = _common.setup_log(snakemake)
    figures = json.loads(Path(snakemake.input.figures).read_text())
    out = Path(snakemake.output[0])
    out.mkdir(parents=True, exist_ok=True)
    n = 0
    for fig in sorted(figures, key=lambda f: f["id"]):
        src = fig.get("src") or ""
        if not src.startswith(PREFIX):
            log.warning("figure %s has no PNG (%s...): not exported", fig["id"], src[:30])
            continue
        # a directory output: Snakemake removes it whole when the job fails, so plain writes suffice
        (out / f"{fig['id']}.png").write_bytes(base64.b64decode(src[len(PREFIX):]))
        n += 1
    log.info("wrote %d figures to %s", n, out)


main(snakemake)  # noqa: F821
