"""Presentation of the vtolstudy results: figures (matplotlib), the HTML/PDF report
(jinja2 + WeasyPrint).  Knows nothing of physics; reads artifacts, writes the report."""
