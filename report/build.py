"""Build the report from artifacts, the validation table and the figure manifests.

Entry point :func:`build_report`; everything it needs comes in as arguments, so
tests call it with synthetic datasets.  Two renderings of one template: "screen"
(report/report.html: the interactive claims table) and "print" (the input of the
PDF, see :mod:`report.pdf`).  Every file is written to a temporary name and renamed
only once all are complete: a failed build leaves no half-written report.  The
figures come drawn (:mod:`report.figspecs`, rule ``report_figures``); this module
imports neither matplotlib nor WeasyPrint unless asked to draw or lay out itself.

Optional sections of other parts of the study: see :data:`SECTIONS`.
"""
from __future__ import annotations

import importlib
import json
import math
import os
import re
from collections.abc import Iterable, Mapping
from pathlib import Path

import jinja2
import markupsafe
import numpy as np
import pandas as pd
import xarray as xr
import yaml

from report import data as D
from report.claims import (FILTERS, NOTE_FOLD, STATUS_CLASS, _audit_artifact_rows, _claim_row,  # noqa: F401
                           _fold, _stage_key, all_claims, claim_filters, vehicle_tables)
from report.inputs import (ReportError, artifact_name, benchmark_totals, data_check_rows,  # noqa: F401
                           load_artifacts, load_benchmarks, read_figures, read_validation)
from report.text import fmt, paper_short, pct, slug  # noqa: F401 (re-exported)
from report import uq as uq_section  # uncertainty stage (report/uq.py)
from report import verdicts as verdict_table  # the verdict table per paper (issue 21)
from vtolstudy.claims import verdict as V
from vtolstudy.claims.provenance import config_hash

TEMPLATES = Path(__file__).parent / "templates"
TEMPLATE = "report.html.j2"

VEHICLE_TITLES = {
    "vertigo": "Vertigo tail-sitter (paper 001)",
    "ducted": "Ducted-fan VTOL fixed-wing drone (paper 000)",
}
#: where the identified values live: (artifact, variable or attribute names;
#: None = every scalar data variable of the artifact)
IDENTIFIED = (
    ("vertigo/propulsion", ("k_N", "eta")),
    ("vertigo/aero", ("chord",)),
    ("vertigo/identified", None),
    ("ducted/trim_hover", ("mass", "ratio", "arm_ratio", "k", "l_ratio", "l_fan", "l_duct")),
)



# ----------------------------------------------------------------- findings
def _stability_finding(ds, re, im, what):
    dim = D.sweep_dim(ds[re])
    R = np.asarray(ds[re].transpose(dim, ...).values, dtype=float)
    s = ds[dim].values
    keep = np.isfinite(R).any(axis=1)
    R, s = R[keep], s[keep]
    if R.size == 0:
        return f"{what}: no valid point in the sweep."
    scale = 1.0 + np.nanmax(np.abs(R))
    tol = 1e-6 * scale
    unstable = np.nanmax(R, axis=1) > tol
    units = ds[dim].attrs.get("units", "")
    n = unstable.size
    if unstable.all():
        txt = f"{what}: unstable at every {dim} of the sweep ({n} points)"
    elif not unstable.any():
        txt = f"{what}: no pole with positive real part at any of the {n} points"
    else:
        us = s[unstable]
        txt = (f"{what}: unstable at {int(unstable.sum())} of {n} points "
               f"({dim} between {us.min():g} and {us.max():g} {units})")
    return txt + f"; largest real part {fmt(np.nanmax(R), 3)} rad/s."


def headline_findings(summ: Mapping, rows: pd.DataFrame, n_largest: int = 6) -> list[str]:
    """The headline sentence (``summary()["text"]``, verbatim), then the largest misses of the counted
    claims, each with its cause (the note's ``cause:`` part): substantive misses (of the model) first,
    then those whose cause is an erratum of the paper, each group by relative error."""
    out = [summ["text"]]
    cnt = V.counted(rows)
    fails = cnt[cnt["status"] == "fail"]
    if len(fails):
        cause = fails["note"].astype(str).map(V.cause_text)
        paper = pd.Series([V.label(r).cause == "erratum" for _, r in fails.iterrows()], index=fails.index)
        worst = fails.assign(r=fails["rel_error"].fillna(np.inf), paper=paper, cause=cause).sort_values(
            ["paper", "r"], ascending=[True, False], kind="stable")
        items = []
        for r in worst.head(n_largest).itertuples():
            size = pct(r.rel_error) or (fmt(r.abs_error, 3) + " " + str(r.unit))
            items.append(f"{r.claim_id} (off by {size}): {r.cause or 'cause not analysed'}")
        out.append(f"Largest misses of the counted claims ({len(fails)} in all; model misses first, then misses "
                   "caused by an erratum of the paper): " + " | ".join(items) + ".")
    if summ.get("missed_calibrations"):
        out.append("Missed calibrations: " + "; ".join(
            f"{m['claim_id']} {fmt(m['reproduced'], 4)} vs {fmt(m['published'], 4)} {m['unit']} "
            f"(tolerance {fmt(m['tolerance'], 3)})" for m in summ["missed_calibrations"]) + ".")
    if summ.get("flagged_fits"):
        out.append("Fit quality flags: " + "; ".join(summ["flagged_fits"]) + ".")
    return out


def findings(vehicle: str, a: Mapping[str, xr.Dataset | None], rows: pd.DataFrame,
             headline: bool = True) -> list[str]:
    """Main findings of one vehicle, computed from its artifacts and validation rows
    (``headline``: begin with :func:`headline_findings`; the report shows those in its verdict
    table instead, :mod:`report.verdicts`, and passes False)."""
    out = []
    if len(rows) and headline:
        out.extend(headline_findings(V.summary(rows), rows))
    try:
        if vehicle == "vertigo" and a.get("trim") is not None:
            tr = a["trim"]
            ok = D.converged_mask(tr, "V")
            if ok.any():
                dm = np.abs(tr["delta_m"].values[ok])
                i = int(np.nanargmax(dm))
                aw = tr["alpha_w"].values[ok]
                j = int(np.nanargmax(aw))
                Vok = tr["V"].values[ok]
                out.append(f"Trim converged at {int(ok.sum())} of {ok.size} speeds; largest elevon deflection "
                           f"|δm| = {fmt(dm[i], 3)}° at V = {Vok[i]:g} m/s; largest effective wing AoA "
                           f"α_w = {fmt(aw[j], 3)}° at V = {Vok[j]:g} m/s.")
        if vehicle == "ducted" and a.get("trim_hover") is not None:
            th = a["trim_hover"]
            if "theta" in th.dims:
                k = int(np.argmin(np.abs(th["theta"].values)))
                pt = th.isel(theta=k)
                parts = [f"{n} = {fmt(float(pt[n]), 4)} {th[n].attrs.get('units', '')}"
                         for n in ("T_fan", "T_duct", "theta_duct") if n in th]
                if parts:
                    out.append(f"Hover balance at θ = {float(th['theta'][k]):g}°: " + ", ".join(parts) + ".")
        if a.get("modes") is not None and "eig_real" in a["modes"]:
            out.append(_stability_finding(a["modes"], "eig_real", "eig_imag", "Open loop"))
        if a.get("lqr") is not None and "cl_eig_real" in a["lqr"]:
            out.append(_stability_finding(a["lqr"], "cl_eig_real", "cl_eig_imag", "Closed loop (LQR)"))
    except (KeyError, ValueError, IndexError) as e:
        raise ReportError(f"{vehicle}: cannot compute the main findings from the artifacts: {e}") from e
    return out


# ----------------------------------------------------------------- assumptions
def config_assumptions(config: Mapping) -> list[dict]:
    """Every tagged parameter of the config whose source is not ``paper``:
    rows {key, value, unit, source, note} (key as a dotted path), sorted."""
    rows = []

    def walk(node, path):
        if isinstance(node, Mapping):
            if "value" in node and "source" in node:
                if node["source"] != "paper":
                    rows.append({"key": ".".join(path), "value": node["value"], "unit": node.get("unit", ""),
                                 "source": node["source"],
                                 "note": node.get("note", node.get("ref", "")),
                                 "bounds": node.get("bounds", "")})
                return
            if "source" in node and node["source"] != "paper" and isinstance(node["source"], str):
                # a tagged block (e.g. LQR weights): its settings, compactly
                body = {k: v for k, v in node.items() if k not in ("source", "note", "ref")}
                rows.append({"key": ".".join(path), "value": json.dumps(body, sort_keys=True),
                             "unit": "", "source": node["source"],
                             "note": node.get("note", node.get("ref", "")), "bounds": ""})
                return
            for k in sorted(node, key=str):
                walk(node[k], path + [str(k)])
        elif isinstance(node, list):
            for i, v in enumerate(node):
                walk(v, path + [str(i)])

    walk(config, [])
    return sorted(rows, key=lambda r: r["key"])


def identified_values(artifacts: Mapping[str, xr.Dataset | None]) -> list[dict]:
    """Identified / derived values read from the artifacts:
    rows {artifact, name, value, stderr, units, long_name} (missing artifacts skipped)."""
    rows = []
    for art, names in IDENTIFIED:
        ds = artifacts.get(art)
        if ds is None:
            continue
        cand = names if names is not None else [
            n for n in sorted(ds.data_vars) if ds[n].ndim == 0 and not n.endswith("_stderr")
            and np.issubdtype(ds[n].dtype, np.number)]
        for n in cand:
            if n in ds.data_vars and ds[n].ndim == 0:
                val, attrs = float(ds[n].values), ds[n].attrs
            elif n in ds.attrs and isinstance(ds.attrs[n], (int, float, np.number)) \
                    and not isinstance(ds.attrs[n], (bool, np.bool_)):
                val, attrs = float(ds.attrs[n]), {}
            elif "value" in ds and "coefficient" in ds.dims and n in [str(c) for c in ds["coefficient"].values]:
                sel = {"coefficient": n}
                if "set" in ds.dims:
                    sets = [str(x) for x in ds["set"].values]
                    sel["set"] = ds.attrs.get("selected_set") if ds.attrs.get("selected_set") in sets else sets[0]
                val = float(ds["value"].sel(sel))
                attrs = {"units": "m" if n == "chord" else "", "long_name": f"coefficient '{n}'"
                         + (f" of the '{sel['set']}' set" if "set" in sel else "")}
                se = float(ds["stderr"].sel(sel)) if "stderr" in ds else ""
                rows.append({"artifact": art, "name": n, "value": val, "stderr": se,
                             "units": attrs["units"], "long_name": attrs["long_name"]})
                continue
            else:
                continue
            se = ""
            for k in (f"{n}_stderr", f"stderr_{n}"):
                if k in ds.data_vars and ds[k].ndim == 0:
                    se = float(ds[k].values)
                elif k in ds.attrs and isinstance(ds.attrs[k], (int, float, np.number)):
                    se = float(ds.attrs[k])
            rows.append({"artifact": art, "name": n, "value": val, "stderr": se,
                         "units": attrs.get("units", attrs.get("units_comment", "")),
                         "long_name": attrs.get("long_name", "")})
    return rows


# ----------------------------------------------------------------- build
def _fit_quality(vehicle, artifacts) -> list[dict]:
    """The vehicle's fit-quality records (``vtolstudy.<vehicle>.extract.fit_quality``), [] if none."""
    try:
        module = importlib.import_module(f"vtolstudy.{vehicle}.extract")
    except ImportError:
        return []
    fn = getattr(module, "fit_quality", None)
    return fn(artifacts) if callable(fn) else []


def _errata_rows(errata) -> list[dict]:
    if errata is None or len(errata) == 0:
        return []
    rows = [{k: ("" if (isinstance(v, float) and math.isnan(v)) else v) for k, v in r.items()}
            for _, r in errata.sort_values("erratum_id").iterrows()]
    for r in rows:
        r["paper_short"] = paper_short(r.get("paper", ""))
    return rows


def _artifact_meta(name, ds, optional, paths=None):
    """An artifact's row of the provenance table; ``paths`` the file each name was read from (a variant's
    trim for ``vertigo/trim_alt``: the table never names a file the study does not write)."""
    d = {"name": name, "path": str((paths or {}).get(name, f"results/{name}.nc")), "present": ds is not None,
         "optional": name in optional}
    if ds is not None:
        for k in ("title", "git_commit", "config_sha256", "history"):
            d[k] = str(ds.attrs.get(k, ""))
    return d


def _vehicle_figures(vehicle, a, validation, manifests):
    """The vehicle's figure entries, numbered; drawn here when no manifest is given."""
    if manifests is not None and vehicle in manifests:
        figs = [dict(f) for f in manifests[vehicle]]
    else:
        from report import figspecs   # matplotlib: only when the figures were not drawn by their rule
        try:
            figs = figspecs.draw_vehicle(vehicle, a, validation)
        except figspecs.FigureError as e:
            raise ReportError(str(e)) from e
    for i, f in enumerate(figs, start=1):
        f["number"] = i
    return figs


#: optional report sections: (name, template). ``report/<name>.py`` provides
#: ``context(inputs, validation, config) -> dict | None`` (None: nothing to show) and
#: ``report/templates/_<name>.html.j2`` renders it (the context is ``section.ctx``).  A
#: section whose module or template is absent is skipped, so each helper adds its own
#: line here (if not already listed) and its own two files.
SECTIONS: list[tuple[str, str]] = [
    # ("uq", "_uq.html.j2"), ("history", "_history.html.j2"), ...: one line per part of the study
    ("history", "_history.html.j2"),   # issue 15: "Since the previous run" (report/history.py)
    ("generic_section", "_generic.html.j2"),   # issue 13: generic linear vehicles (report/generic.py)
    ("beyond", "_beyond.html.j2"),   # issue 24: optimised transitions and robustness (report/beyond.py)
    # (the model variants, issue 10, have their own include: context()["variants"])
]


def optional_sections(inputs: Mapping[str, Mapping], validation: pd.DataFrame, config: Mapping,
                      sections: Iterable[tuple[str, str]] | None = None) -> list[dict]:
    """Contexts of the optional sections that are present: ``[{name, template, ctx}]``."""
    out, seen = [], set()
    for name, template in (SECTIONS if sections is None else sections):
        if name in seen or not (TEMPLATES / template).is_file():
            continue                      # listed twice (two helpers added the same line), or absent
        seen.add(name)
        try:
            module = importlib.import_module(f"report.{name}")
        except ModuleNotFoundError as e:
            if e.name in (f"report.{name}", "report"):
                continue
            raise
        ctx = module.context(inputs.get(name, {}), validation, config)
        if ctx is not None:
            out.append({"name": name, "template": template, "ctx": ctx})
    return out


def _variants_section(artifacts, validation, config):
    """The model-variants section (report/variants.py, issue 10), or None.  It still draws its own
    figures here (matplotlib, loaded only when the variant artifacts are present)."""
    if not any(str(n).startswith("vertigo/variants/") and a is not None for n, a in artifacts.items()):
        return None
    from report import variants
    return variants.from_config(artifacts, validation, config)


def context(artifacts: Mapping[str, xr.Dataset | None], validation: pd.DataFrame, config: Mapping,
            provenance: Mapping, *, optional: Iterable[str] = (), expected: Iterable[str] | None = None,
            errata: Mapping[str, pd.DataFrame] | None = None, title: str | None = None,
            figures: Mapping[str, list[dict]] | None = None,
            sections: Mapping[str, Mapping] | None = None) -> dict:
    """Everything the template needs.

    ``figures``: per vehicle the manifest entries of :func:`report.figspecs.draw_vehicle`
    (the ``report_figures`` rule's output); when None they are drawn here (tests).
    ``sections``: inputs of the optional sections (see :data:`SECTIONS`), ``{name: inputs}``.

    Raises :class:`ReportError` when a required artifact (in ``expected`` and not
    in ``optional``) is absent or ``None``, or when the validation table lacks a column.
    """
    optional = set(optional)
    expected = sorted(set(expected) if expected is not None else set(artifacts))
    for name in expected:
        if artifacts.get(name) is None and name not in optional:
            raise ReportError(f"required artifact '{name}' (results/{name}.nc) is missing; "
                              f"the report needs it (optional ones are {sorted(optional)})")
    need = set(V.VALIDATION_COLUMNS)
    if not need <= set(validation.columns):
        raise ReportError(f"validation table lacks column(s) {sorted(need - set(validation.columns))}")
    vehicles = list(config.get("vehicles") or sorted({n.split('/')[0] for n in expected}))
    generic = set((config.get("generic_vehicles") or {}))
    # a generic vehicle (no paper) has its own section (report/generic_section.py), never a paper section
    vehicles = [v for v in vehicles if v not in generic or (validation["vehicle"] == v).any()]
    extra_inputs = sections
    sections = []
    for v in vehicles:
        a = {n.split("/", 1)[1]: artifacts.get(n) for n in expected if n.startswith(v + "/")}
        rows = validation[validation["vehicle"] == v]
        counts = V.summary(rows, fits=_fit_quality(v, artifacts))
        groups, audit, locations = vehicle_tables(v, rows)
        figs = _vehicle_figures(v, a, validation, figures)
        sections.append({
            "vehicle": v, "title": VEHICLE_TITLES.get(v, v), "counts": counts, "number": len(sections) + 1,
            "paper_short": paper_short(rows["paper"].iloc[0]) if len(rows) else v,
            "verdicts": verdict_table.table(rows, counts),
            "identification": verdict_table.identification(a.get("identified")),   # issue 28
            "findings": findings(v, a, rows, headline=False),
            "errata": _errata_rows((errata or {}).get(v)),
            "groups": groups, "audit": audit, "locations": locations, "figures": figs,
            "audit_artifact": _audit_artifact_rows(a.get("audit")) if "audit" in a else None,
            "audit_missing": "audit" in a and a.get("audit") is None,
            "n_claims": int(len(rows)),
            "artifacts": [_artifact_meta(f"{v}/{n}", a[n], optional, provenance.get("artifact_paths"))
                          for n in sorted(a)],
        })
    plain = json.loads(json.dumps(config, default=str))
    cfg_yaml = yaml.safe_dump(plain, sort_keys=False, allow_unicode=True, width=100)
    cfg_compact = yaml.safe_dump(plain, sort_keys=False, allow_unicode=True, width=120, default_flow_style=None)
    missing_optional = [n for n in expected if artifacts.get(n) is None]
    variants_ctx = _variants_section(artifacts, validation, config)  # issue 10 (report/variants.py)
    uq_ctx = uq_section.context(artifacts, validation)  # uncertainty stage (report/uq.py), None when off
    extra = optional_sections(extra_inputs or {}, validation, config)
    toc = table_of_contents(sections, variants=variants_ctx is not None, uq=uq_ctx is not None, extra=extra)
    verdict_ids = {c["claim_id"] for s in sections for g in s["verdicts"]["causes"] for c in g["claims"]}
    for s in sections:
        for g in s["groups"] + [{"rows": s["audit"]}]:
            for r in g["rows"]:
                r["vehicle_number"] = s["number"]
    # issue 30: after an edit, one box at the top (page 1 of the PDF) says what changed since the previous run
    change_box = next((x["ctx"].get("box") for x in extra if x["name"] == "history" and x.get("ctx")), None)
    return {
        "toc": toc, "num": {t["id"]: t["number"] for t in toc}, "verdict_ids": verdict_ids,
        "change_box": change_box,
        "title": title or "vtolstudy: reproduction of two VTOL flight-dynamics studies",
        "sections": sections,
        "claims": all_claims(validation, sections),
        "filters": claim_filters(validation),
        "extra_sections": extra,
        "n_claims": int(len(validation)),
        "assumptions": config_assumptions(config),
        "identified": [{**r, "value_s": fmt(r["value"], 5),
                        "stderr_s": verdict_table.identified_stderr(r["artifact"], r["name"], fmt(r["stderr"], 3),
                                                                    artifacts)}
                       for r in identified_values(artifacts)],
        "missing_optional": missing_optional,
        "variants": variants_ctx,
        "uq": uq_ctx,
        "errata_ids": sorted({str(e["erratum_id"]) for df in (errata or {}).values() if df is not None
                              for _, e in df.iterrows()}),
        "prov": {
            "git_commit": provenance.get("git_commit", "unknown"),
            "built_utc": provenance.get("built_utc", ""),
            "command": provenance.get("command", ""),
            "reruns": list(provenance.get("reruns") or []),   # issue 22: why this run rebuilt what it did
            "config_sha256": config_hash(config),
            "config_yaml": cfg_yaml,
            "config_compact": cfg_compact,
            "inputs": data_check_rows(provenance.get("data_check")),
            # listed once: a file of the data package (claims, errata tables) is in "inputs" already
            "other_inputs": sorted((k, v) for k, v in (provenance.get("input_sha256") or {}).items()
                                   if k not in {r["path"] for r in data_check_rows(provenance.get("data_check"))}),
            "versions": sorted((provenance.get("versions") or {}).items()),
            "benchmarks": [{**b, "s_s": fmt(b.get("s"), 4)} for b in provenance.get("benchmarks", [])],
            "bench_totals": benchmark_totals(provenance.get("benchmarks", [])),
        },
    }


def table_of_contents(sections: list[dict], *, variants: bool, uq: bool, extra: list[dict]) -> list[dict]:
    """The report's numbered sections in their order: per paper (summary, verdicts, figures), the
    model variants, the uncertainty, the optional sections, the errata, the claims, the
    assumptions, the provenance.  ``[{id, title, number, subs: [(anchor, label)]}]``."""
    toc = [{"id": s["vehicle"], "title": s["title"],
            "subs": [(f"{s['vehicle']}-summary", "summary"), (f"{s['vehicle']}-verdicts", "verdicts"),
                     (f"{s['vehicle']}-figures", "figures")]} for s in sections]
    if variants:
        toc.append({"id": "variants", "title": "Model variants",
                    "subs": [("variants-ablation", "ablation"), ("fig-variants-trim", "trim of every variant")]})
    if uq:
        toc.append({"id": "uncertainty", "title": "Uncertainty of the Vertigo reproduction", "subs": []})
    for x in extra:
        toc.append({"id": f"section-{x['name']}", "title": (x.get("ctx") or {}).get("title", x["name"]),
                    "subs": []})
    toc += [{"id": "errata", "title": "Errata of the papers",
             "subs": [(f"{s['vehicle']}-errata", s["vehicle"]) for s in sections]},
            {"id": "claims", "title": "All claims", "subs": []},
            {"id": "assumptions", "title": "Assumptions and identified values", "subs": []},
            {"id": "provenance", "title": "Provenance", "subs": []}]
    for i, t in enumerate(toc, start=1):
        t["number"] = i
    return toc


def link_errata(text, ids) -> markupsafe.Markup:
    """Escape ``text`` and turn every erratum id of ``ids`` in it into a link to its row."""
    out = str(markupsafe.escape(text))
    if ids:
        pattern = re.compile(r"(?<![\w-])(" + "|".join(re.escape(i) for i in sorted(ids, key=len, reverse=True))
                             + r")(?![\w-])")
        out = pattern.sub(lambda m: f'<a href="#erratum-{slug(m.group(1))}">{m.group(1)}</a>', out)
    return markupsafe.Markup(out)


def breakable_text(text) -> markupsafe.Markup:
    """Escape an identifier and let it break only after its dots, underscores, slashes and commas
    (``<wbr>``), so a narrow cell wraps ``vertigo.lqr.Q_diag`` at its parts, never inside a word."""
    out = str(markupsafe.escape(text))
    return markupsafe.Markup(re.sub(r"([._/,])(?=\S)", r"\1<wbr>", out))


@jinja2.pass_context
def breakable(ctx, text) -> markupsafe.Markup:
    """:func:`breakable_text` in the print rendering (the PDF's narrow cells); the screen rendering keeps
    the identifier as one searchable string."""
    return breakable_text(text) if ctx.get("mode") == "print" else markupsafe.escape(text)


#: print scale of every figure: a figure of W inches is printed W * 25.4 * PRINT_SCALE mm wide, so the type of
#: every figure has one size on paper (issue 30: short figures printed at full width had twice the type of
#: tall ones shrunk to a maximum height); the tallest (5.3 in) stays under 90 mm
PRINT_SCALE = 0.65
#: the figures' resolution, report.style.DPI (not imported: this module does without matplotlib; a test
#: keeps the two equal)
FIGURE_DPI = 120


def png_size(src: str) -> tuple[int, int] | None:
    """(width, height) in pixels of a PNG data URI (from its IHDR chunk), None when it is not one."""
    import base64
    try:
        head = base64.b64decode(str(src).split(",", 1)[1][:44])
    except (IndexError, ValueError):
        return None
    if head[:8] != b"\x89PNG\r\n\x1a\n" or len(head) < 24:
        return None
    return int.from_bytes(head[16:20], "big"), int.from_bytes(head[20:24], "big")


@jinja2.pass_context
def print_size(ctx, src) -> str:
    """The inline style of a figure's <img> in the print rendering: its width on paper at
    :data:`PRINT_SCALE` (the figures are drawn at style.DPI); '' on screen or for an unknown image."""
    size = png_size(src) if ctx.get("mode") == "print" else None
    if not size:
        return ""
    return f"width: {size[0] / FIGURE_DPI * 25.4 * PRINT_SCALE:.1f}mm; max-height: none"


def render_html(ctx: Mapping, mode: str = "screen") -> str:
    """The report as HTML: ``mode`` "screen" (interactive claims table, inline JS) or
    "print" (condensed tables, compact config appendix; the input of the PDF)."""
    if mode not in ("screen", "print"):
        raise ValueError(f"render mode '{mode}' unknown; allowed: screen, print")
    return environment().get_template(TEMPLATE).render(**ctx, mode=mode)


def environment() -> jinja2.Environment:
    """The report's jinja2 environment with its filters (a partial rendered alone in a test uses it too)."""
    env = jinja2.Environment(loader=jinja2.FileSystemLoader(str(TEMPLATES)),
                             autoescape=jinja2.select_autoescape(["html", "j2"]),
                             undefined=jinja2.StrictUndefined, trim_blocks=True, lstrip_blocks=True)
    env.filters["link_errata"] = link_errata
    env.filters["slug"] = slug
    env.filters["fold"] = _fold
    env.filters["breakable"] = breakable
    env.filters["print_size"] = print_size
    return env


def _atomic_write(path: Path, data: bytes) -> Path:
    """Write ``data`` to a temporary file next to ``path``; return the temp path."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    tmp.write_bytes(data)
    return tmp


def write_all(files: Mapping[str | os.PathLike, bytes]) -> None:
    """Write every file, or none: temporary names first, renamed once all are written."""
    tmps = []
    try:
        for path, data in files.items():
            tmps.append((_atomic_write(Path(path), data), Path(path)))
    except BaseException:
        for t, _ in tmps:
            t.unlink(missing_ok=True)
        raise
    for t, final in tmps:
        os.replace(t, final)


def build_report(artifacts: Mapping[str, xr.Dataset | None], validation: pd.DataFrame, config: Mapping,
                 provenance: Mapping, out_html, out_pdf=None, *, out_print=None, optional: Iterable[str] = (),
                 expected: Iterable[str] | None = None, errata: Mapping[str, pd.DataFrame] | None = None,
                 title: str | None = None, figures: Mapping[str, list[dict]] | None = None,
                 sections: Mapping[str, Mapping] | None = None) -> dict:
    """Render the report HTML (and its print version ``out_print``, and the PDF when
    ``out_pdf``); nothing is written unless all succeed.

    artifacts : ``{"vertigo/trim": Dataset | None, ...}``; None = not produced.
    validation : results/validation.csv as a DataFrame (``VALIDATION_COLUMNS``).
    config : the full study config (shown in the provenance section, with its sha256).
    provenance : {git_commit, built_utc, command, data_check (results/data_check.json
        content), input_sha256 {path: sha}, versions {package: version}, benchmarks
        (:func:`load_benchmarks`)}; every key optional.
    optional, expected : artifact names that may be missing / that the report reads
        (default: the keys of ``artifacts``).
    figures : per vehicle the figure manifest (drawn here when None).

    Returns the template context (for tests).  Raises :class:`ReportError`.
    """
    ctx = context(artifacts, validation, config, provenance, optional=optional, expected=expected,
                  errata=errata, title=title, figures=figures, sections=sections)
    files = {out_html: render_html(ctx, "screen").encode("utf-8")}
    if out_print is not None or out_pdf is not None:
        printed = render_html(ctx, "print")
        if out_print is not None:
            files[out_print] = printed.encode("utf-8")
        if out_pdf is not None:
            from report import pdf   # WeasyPrint: only when a PDF is asked for
            files[out_pdf] = pdf.render_pdf(printed)
    write_all(files)
    return ctx
