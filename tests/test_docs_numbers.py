"""Numbers the README states about a run are checked against the run (issue 30, item 7): the CSV files of
``compare --out``, the page count of the built PDF, no job count or timing copied into the Quickstart (the run
prints them), the package's license.  The PDF test reads the report the study built (skipped before it is;
.ci/run builds it first)."""
import re
import tomllib
from pathlib import Path

import pandas as pd
import pytest

from vtolstudy.claims import history as H

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text(encoding="utf-8")
PDF = ROOT / "report" / "report.pdf"


def section(title: str) -> str:
    return README.split(f"## {title}", 1)[1].split("\n## ", 1)[0]


def test_compare_out_lists_every_csv_it_writes():
    text = " ".join(section("What did my edit change? (run history)").split())
    m = re.search(r"`--out DIR` writes (.*?)\(every moved stage output", text)
    assert m, "the README no longer says what --out writes"
    named = re.findall(r"`(\w+)\.csv`", m.group(1))
    val = pd.DataFrame({"claim_id": ["a"], "reproduced": [1.0], "status": ["pass"], "q025": [0.9], "q975": [1.1]})
    snap = H.Snapshot("0001_" + "a" * 12, {"x": 1}, val)
    assert named == list(H.compare(snap, snap).tables())


def test_quickstart_copies_no_job_count_or_timing():
    quick = section("Quickstart")
    assert not re.search(r"\b\d+ jobs\b", quick), "a job count in the Quickstart goes stale: the run prints it"
    assert not re.search(r"\b\d+(\.\d+)? s of CPU\b", quick)


def pdf_pages(path: Path) -> int:
    """Pages of a PDF: its /Type /Page objects, in the file and in its compressed object streams (WeasyPrint
    writes those), counted without a PDF library."""
    import zlib
    data = path.read_bytes()
    chunks = [data]
    for m in re.finditer(rb"stream\r?\n(.*?)\r?\nendstream", data, re.S):
        try:
            chunks.append(zlib.decompress(m.group(1)))
        except zlib.error:
            pass
    return sum(len(re.findall(rb"/Type\s*/Page(?![s\w])", c)) for c in chunks)


def test_built_pdf_within_the_page_count_the_readme_states():
    m = re.search(r"at most (\d+) A4 landscape pages", README)
    assert m, "the README no longer states the PDF's page count"
    if not PDF.is_file():
        pytest.skip("report/report.pdf is not built (run the study: the README's first command)")
    n = pdf_pages(PDF)
    assert 0 < n <= int(m.group(1)), f"report.pdf has {n} pages; the README says at most {m.group(1)}"


PRINT_HTML = ROOT / "results" / "report" / "print.html"
LATEST = ROOT / "results" / "history" / "latest.json"


def _after_an_edit(new: H.Snapshot) -> H.Snapshot:
    """A previous run that differs from ``new`` as much as an edit does, and more: one config key, every
    artifact, every reproduced value and every stage output 10 % off, three claims of another status."""
    import copy
    import dataclasses
    config = copy.deepcopy(dict(new.config))
    config.setdefault("vertigo", {}).setdefault("lqr", {}).setdefault("Q_diag", {})["u"] = 0.5
    val = new.validation.copy()
    val["reproduced"] = pd.to_numeric(val["reproduced"], errors="coerce") * 1.1
    flip = val.index[val["status"].astype(str).isin(["pass", "fail"])][:3]
    val.loc[flip, "status"] = val.loc[flip, "status"].map({"pass": "fail", "fail": "pass"})
    outputs = {path: {**o, "values": {k: ([v[0] * 1.1, *v[1:]] if isinstance(v[0], (int, float)) and not
                                          isinstance(v[0], bool) else v) for k, v in o.get("values", {}).items()}}
               for path, o in new.outputs.items()}
    artifacts = {path: {**a, "sha256": "0" * 64, "values_sha256": "0" * 64} for path, a in new.artifacts.items()}
    return dataclasses.replace(new, id="0000_previous000", config=config, validation=val, outputs=outputs,
                               artifacts=artifacts, config_sha256="")


def test_the_print_after_an_edit_stays_within_the_page_count_the_readme_states():
    """The README's page count holds after an edit too (issue 30: 30 pages on the default config, 31 after the
    LQR-weight edit): the built print version with the box on page 1 and the section "Since the previous run"
    of an edit that moves every value and flips three claims, laid out by WeasyPrint."""
    m = re.search(r"at most (\d+) A4 landscape pages", README)
    assert m
    if not PRINT_HTML.is_file() or not LATEST.is_file():
        pytest.skip("the study is not built (run the study: the README's first command)")
    from report import build, pdf
    from report import history as RH
    _, new = RH.load_pair(LATEST)
    ctx = RH.section_context((_after_an_edit(new), new))
    assert ctx["box"] and ctx["flips"] and ctx["moves"]
    html = PRINT_HTML.read_text(encoding="utf-8")
    sec = re.search(r'(<section id="section-history" class="extra">)(.*?)(</section>)', html, re.S)
    assert sec, "the print version has no history section"
    number = int(re.search(r"<h2>(\d+)\. ", sec.group(2)).group(1))
    env = build.environment()
    part = env.get_template("_history.html.j2").render(section={"name": "history", "ctx": ctx}, number=number,
                                                       mode="print")
    box = env.get_template("_change_box.html.j2").render(b=ctx["box"], num={"section-history": number},
                                                         mode="print")
    html = html[:sec.start(2)] + part + html[sec.end(2):]
    html = re.sub(r'<aside class="changes" id="changes-box">.*?</aside>', "", html, flags=re.S)
    html = html.replace('<nav class="toc" id="contents">', box + '\n<nav class="toc" id="contents">', 1)
    n = len(pdf.document(html).pages)
    assert n <= int(m.group(1)), f"after an edit the PDF has {n} pages; the README says at most {m.group(1)}"


def test_pyproject_declares_the_license_of_the_license_file():
    meta = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    lic = meta.get("license")
    text = lic if isinstance(lic, str) else (lic or {}).get("text", "")
    assert text and text.split()[0] in (ROOT / "LICENSE").read_text().splitlines()[0]


REPORT_HTML = ROOT / "report" / "report.html"


def named_files(html: str) -> set[str]:
    """Every project path the report names in <code> (results/, data/, benchmarks/, logs/, report/, tools/),
    placeholders such as ``<name>`` left out."""
    import html as htmllib
    out = set()
    for code in re.findall(r"<code>(.*?)</code>", html, re.S):
        text = htmllib.unescape(re.sub(r"<[^>]+>", "", code)).strip()
        for p in re.findall(r"(?<![\w./-])((?:results|data|benchmarks|logs|report|tools)/[\w./-]+)", text):
            if "<" not in p and not p.endswith("/"):
                out.add(p.rstrip(".,;:"))
    return out


def test_named_files_reads_paths_not_placeholders():
    html = ("<code>results/vertigo/trim.nc</code> <code>results/vertigo/variants/&lt;name&gt;/trim.nc</code> "
            "<code>python tools/compare_runs.py</code> <code>results/history/</code>")
    assert named_files(html) == {"results/vertigo/trim.nc", "tools/compare_runs.py"}


def test_every_file_the_built_report_names_exists():
    if not REPORT_HTML.is_file():
        pytest.skip("report/report.html is not built (run the study: the README's first command)")
    missing = sorted(p for p in named_files(REPORT_HTML.read_text(encoding="utf-8")) if not (ROOT / p).exists())
    assert missing == [], f"the report names files the study does not write: {missing}"
