"""Open the report in headless Chromium: every image loads, the table has a row per claim, and
the claims table's filters leave the expected rows.

Uses the report's own load script, which sets data-images-total / -loaded / -ok
and data-claim-rows on <body>; read back through --dump-dom.  Skipped only when
Chromium is absent.
"""
import html as htmllib
import os
import re
import shutil
import subprocess
import sys
from html.parser import HTMLParser
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))   # sibling test modules (pytest runs with --import-mode=importlib)
from test_report import make, synthetic_validation  # noqa: E402

pytestmark = pytest.mark.browser

CHROMIUM = shutil.which("chromium") or ("/usr/bin/chromium" if Path("/usr/bin/chromium").exists() else None)
#: in CI (CI=true) a missing browser is a failure, never a silent skip
IN_CI = os.environ.get("CI", "").strip().lower() in ("1", "true", "yes")


def require_chromium():
    """Skip without chromium on a developer machine; fail in CI."""
    if CHROMIUM is None:
        msg = "chromium is not installed (apt-get install chromium; .ci/run installs it)"
        if IN_CI:
            pytest.fail(f"CI=true but {msg}: the browser tests must run in CI")
        pytest.skip(msg)


@pytest.fixture
def chromium_required():
    require_chromium()


needs_chromium = pytest.mark.usefixtures("chromium_required")
ROOT = Path(__file__).resolve().parents[2]

FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--disable-extensions", "--hide-scrollbars", "--mute-audio"]


def chromium(args, profile: Path, timeout=90) -> subprocess.CompletedProcess:
    profile.mkdir(parents=True, exist_ok=True)
    cmd = [CHROMIUM, *FLAGS, f"--user-data-dir={profile}", *args]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)


def body_attrs(dom: str) -> dict:
    m = re.search(r"<body([^>]*)>", dom)
    assert m, "no <body> in the dumped DOM"
    return {k: htmllib.unescape(v) for k, v in re.findall(r'([\w-]+)="([^"]*)"', m.group(1))}


def check_in_browser(report: Path, n_claims: int, screenshot: Path, tmp: Path) -> dict:
    url = report.resolve().as_uri()
    res = chromium(["--virtual-time-budget=15000", "--dump-dom", url], tmp / "profile-dom")
    assert res.returncode == 0, res.stderr[-2000:]
    attrs = body_attrs(res.stdout)
    assert attrs.get("data-images-ok") == "yes", (
        f"images loaded {attrs.get('data-images-loaded')} of {attrs.get('data-images-total')}")
    n_img = len(re.findall(r"<img\b", report.read_text()))
    assert int(attrs["data-images-total"]) == n_img > 0
    assert int(attrs["data-images-loaded"]) == n_img
    assert int(attrs["data-claim-rows"]) == n_claims
    rows = re.findall(r'<tr id="claim-[^"]+" class="claim-row', res.stdout)
    assert len(rows) == n_claims
    shot = chromium(["--window-size=1280,2400", f"--screenshot={screenshot}", url], tmp / "profile-shot")
    assert shot.returncode == 0, shot.stderr[-2000:]
    assert screenshot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert screenshot.stat().st_size > 20_000        # a rendered page, not a blank one
    return attrs


@needs_chromium
def test_synthetic_report_in_browser(tmp_path):
    _, html_path, _ = make(tmp_path, pdf=False)
    attrs = check_in_browser(html_path, len(synthetic_validation()), tmp_path / "screenshot.png", tmp_path)
    assert int(attrs["data-images-total"]) == 10


@needs_chromium
def test_missing_image_is_detected(tmp_path):
    """The check can fail: a broken image is reported as not loaded."""
    page = tmp_path / "broken.html"
    page.write_text((ROOT / "report/templates/report.html.j2").read_text().split("<body", 1)[0]
                    + '<body><img src="data:image/png;base64,AAAA"><table><tr class="claim-row"></tr></table>'
                    + re.search(r"<script>.*?</script>", (ROOT / "report/templates/report.html.j2").read_text(),
                                re.S).group(0) + "</body></html>")
    res = chromium(["--virtual-time-budget=5000", "--dump-dom", page.as_uri()], tmp_path / "profile")
    attrs = body_attrs(res.stdout)
    assert attrs["data-images-ok"] == "no" and attrs["data-images-loaded"] == "0"


def visible_rows(dom: str) -> list[str]:
    """Claim ids of the table rows the page's script left visible (no ``hidden`` attribute)."""
    rows = re.findall(r'<tr id="claim-[^"]+" class="claim-row[^"]*"([^>]*)>', dom)
    return [re.search(r'data-claim-id="([^"]+)"', r).group(1) for r in rows if not re.search(r"\bhidden\b", r)]


@needs_chromium
@pytest.mark.parametrize("query, expect", [
    ("paper=001;role=validation", lambda v: v.paper.str.startswith("001") & (v.role == "validation")),
    ("status=fitted, missed", lambda v: v.status.str.startswith("fitted, missed")),
    ("paper=000;q=t_fan", lambda v: v.paper.str.startswith("000") & v.quantity.str.lower().str.contains("t_fan")),
    ("kind=structural", lambda v: v.kind == "structural"),
])
def test_claims_table_filters_in_browser(tmp_path, query, expect):
    """The table's own script filters the rows (filters set from the address, as a reader's link does)."""
    _, html_path, _ = make(tmp_path, pdf=False)
    val = synthetic_validation()
    want = sorted(val.loc[expect(val), "claim_id"])
    assert 0 < len(want) < len(val)
    res = chromium(["--virtual-time-budget=10000", "--dump-dom", html_path.resolve().as_uri() + "#claims:" + query],
                   tmp_path / "profile")
    assert res.returncode == 0, res.stderr[-2000:]
    assert sorted(visible_rows(res.stdout)) == want
    assert int(body_attrs(res.stdout)["data-visible-rows"]) == len(want)
    assert f"{len(want)} of {len(val)} claims" in res.stdout


def test_missing_chromium_fails_in_ci(monkeypatch):
    """The CI rule itself: without chromium, CI=true fails the browser tests instead of skipping."""
    import test_browser as tb
    monkeypatch.setattr(tb, "CHROMIUM", None)
    monkeypatch.setattr(tb, "IN_CI", True)
    with pytest.raises(pytest.fail.Exception, match="CI=true"):
        tb.require_chromium()
    monkeypatch.setattr(tb, "IN_CI", False)
    with pytest.raises(pytest.skip.Exception):
        tb.require_chromium()


# ----------------------------------------------------------------- issue 21: the real report at a glance
REAL_REPORT = ROOT / "report" / "report.html"
WINDOW = 1400


def open_at(url: str, tmp: Path, width: int = WINDOW) -> dict:
    res = chromium([f"--window-size={width},1000", "--virtual-time-budget=20000", "--dump-dom", url],
                   tmp / f"profile-{width}")
    assert res.returncode == 0, res.stderr[-2000:]
    return {"dom": res.stdout, **body_attrs(res.stdout)}


class _Headings(HTMLParser):
    """The first numbered <h2> inside each <section id=...>, whatever precedes it in the section
    (a wrapper <div>, a <style> block of an optional section's partial)."""

    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.stack, self.out, self.in_h2, self.text = [], [], False, ""

    def handle_starttag(self, tag, attrs):
        if tag == "section":
            self.stack.append([dict(attrs).get("id"), False])
        elif tag == "h2" and self.stack and not self.stack[-1][1]:
            self.in_h2, self.text = True, ""

    def handle_endtag(self, tag):
        if tag == "section" and self.stack:
            self.stack.pop()
        elif tag == "h2" and self.in_h2:
            self.in_h2 = False
            self.stack[-1][1] = True
            m = re.match(r"\s*(\d+)\. ", self.text)
            if m and self.stack[-1][0]:
                self.out.append((self.stack[-1][0], m.group(1)))

    def handle_data(self, data):
        if self.in_h2:
            self.text += data


def section_headings(dom: str) -> list[tuple[str, str]]:
    """``[(section id, number)]`` of every section's numbered heading, in page order."""
    p = _Headings()
    p.feed(dom)
    return p.out


def test_section_headings_reads_any_section_layout():
    """The reading the contents are checked against: a heading after a <style> block or a wrapper
    counts, a subsection's heading (h3) or a nested section's second h2 does not."""
    dom = ('<section id="a"><h2>1. A</h2><h2>9. not this</h2></section>'
           '<section id="b"><div id="x"><style>p {}</style><h2>2. B</h2></div></section>'
           '<section id="c"><h3>3.1 no</h3></section><section id="d"><h2>Unnumbered</h2></section>')
    assert section_headings(dom) == [("a", "1"), ("b", "2")]


@needs_chromium
def test_real_report_verdicts_contents_and_widths(tmp_path):
    """The report the study built (report/report.html, written by `snakemake --cores 2`): a verdict
    table per paper with a cause per miss, numbered contents in the order of the sections, and no
    table wider than a 1400-px window."""
    if not REAL_REPORT.is_file():
        pytest.skip("report/report.html is not built (run the study: snakemake --cores 2)")
    page = open_at(REAL_REPORT.resolve().as_uri(), tmp_path)
    dom = page["dom"]
    assert page["data-images-ok"] == "yes"
    for paper in ("vertigo", "ducted"):
        m = re.search(rf'<table class="verdicts" id="{paper}-verdict-table" data-misses="(\d+)">(.*?)</table>', dom, re.S)
        assert m, f"no verdict table for {paper}"
        listed = re.findall(r'<a href="#claim-', m.group(2))
        assert len(listed) == int(m.group(1)) > 0           # every counted miss under one cause
    toc = re.search(r'<nav class="toc" id="contents">(.*?)</nav>', dom, re.S).group(1)
    entries = re.findall(r'<li><a href="#([^"]+)">(\d+)\. ', toc)
    h2 = section_headings(dom)
    assert [int(n) for _, n in entries] == list(range(1, len(entries) + 1))
    assert [(i, n) for i, n in entries] == [(i, n) for i, n in h2 if i in dict(entries)]
    assert len(entries) >= 8
    assert int(page["data-widest-table"]) <= int(page["data-window-width"]) == WINDOW, page["data-widest-table-id"]
    assert int(page["data-page-width"]) <= WINDOW


@needs_chromium
@pytest.mark.parametrize("query, named, expect", [
    ("paper=002", "paper=002", lambda v: v.paper.notna()),                       # unknown: named, ignored
    ("status=Fail", None, lambda v: v.status == "fail"),                          # any case
    ("paper=001;stat=fail", "'stat' is not a filter", lambda v: v.paper.str.startswith("001")),
])
def test_unknown_filter_is_named_and_ignored(tmp_path, query, named, expect):
    _, html_path, _ = make(tmp_path, pdf=False)
    val = synthetic_validation()
    want = sorted(val.loc[expect(val), "claim_id"])
    page = open_at(html_path.resolve().as_uri() + "#claims:" + query, tmp_path)
    assert sorted(visible_rows(page["dom"])) == want
    warn = re.search(r'<p class="warning" id="claims-filter-warning"([^>]*)>([^<]*)</p>', page["dom"])
    if named:
        assert "hidden" not in warn.group(1) and named in warn.group(2), warn.group(0)
        assert page["data-filter-unknown"] == "1"
    else:
        assert "hidden" in warn.group(1) and page["data-filter-unknown"] == "0"
