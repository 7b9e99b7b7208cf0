"""report_pdf: report/report.pdf from the print version of the report (results/report/print.html,
written by report_html) with WeasyPrint (report.pdf).  The only step that imports WeasyPrint;
no xarray, no matplotlib.

Inputs (named): print_html. Output (named): pdf.
"""
import logging
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))  # repository root: the report/ package
sys.path.append(str(Path(__file__).parent))  # appended: "report" must stay the package
import _common  # noqa: E402  (atomic write, the sidecar; imports neither xarray nor matplotlib)

from report import pdf  # noqa: E402


def main(snakemake):
    handlers = [logging.StreamHandler(sys.stderr)]
    if len(snakemake.log):
        Path(snakemake.log[0]).parent.mkdir(parents=True, exist_ok=True)
        handlers.append(logging.FileHandler(snakemake.log[0], mode="w"))
    logging.basicConfig(level=logging.INFO, handlers=handlers, force=True, format="%(levelname)s %(name)s: %(message)s")
    log = logging.getLogger("report_pdf")
    html = Path(snakemake.input.print_html).read_text(encoding="utf-8")
    doc = pdf.document(html)
    data = doc.write_pdf()
    out = Path(snakemake.output.pdf)
    _common.set_job(snakemake)
    _common.record_inputs(snakemake)
    with _common.atomic_path(out) as tmp:      # records report.pdf's hash and provenance (issue 22)
        tmp.write_bytes(data)
    log.info("wrote %s (%d pages)", out, len(doc.pages))


main(snakemake)  # noqa: F821
