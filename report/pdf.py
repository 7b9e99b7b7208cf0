"""The PDF of the report: WeasyPrint lays out the print version of the HTML.

The only module of the report that imports WeasyPrint (the ``report_pdf`` rule).
"""
from __future__ import annotations

import logging
import os
from pathlib import Path

TEMPLATES = Path(__file__).parent / "templates"


def document(html: str, base_url: str | os.PathLike | None = None):
    """The laid-out WeasyPrint document of ``html`` (``.pages``, ``.write_pdf()``)."""
    logging.getLogger("weasyprint").setLevel(logging.WARNING)   # no per-page progress lines
    logging.getLogger("fontTools").setLevel(logging.WARNING)
    from weasyprint import HTML
    return HTML(string=html, base_url=str(base_url or TEMPLATES)).render()


def render_pdf(html: str, base_url: str | os.PathLike | None = None) -> bytes:
    """PDF bytes of ``html`` (the print CSS of the template paginates it)."""
    return document(html, base_url).write_pdf()
