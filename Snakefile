# vtolstudy: reproduction of two VTOL flight-dynamics studies.
# Entry point: config and data checks, includes, rule all.  See docs/architecture.md.
import os
import sys

from snakemake.utils import min_version

min_version("9.0")


include: "workflow/rules/integrity.smk"


# the strict config layer (vtolstudy.configcheck) and the data package, before any job
check_config_text("config/config.yaml")
for _f in getattr(workflow, "overwrite_configfiles", None) or []:  # --configfile FILE
    check_config_text(str(_f))


configfile: "config/config.yaml"


DATA_RESOURCES = check_datapackage()
check_config_in_place(DATA_RESOURCES)  # also fills the schema's defaults (snakemake.utils.validate costs 0.7 s)


report: "workflow/report/workflow.rst"


include: "workflow/rules/common.smk"
include: "workflow/rules/data.smk"
include: "workflow/rules/vertigo.smk"
include: "workflow/rules/ducted.smk"
include: "workflow/rules/modes.smk"
include: "workflow/rules/uq.smk"
include: "workflow/rules/report.smk"
include: "workflow/rules/variants.smk"
include: "workflow/rules/history.smk"
include: "workflow/rules/beyond.smk"
include: "workflow/rules/ecosystem.smk"
include: "workflow/rules/snakemake_report.smk"
include: "workflow/rules/provenance.smk"  # helpers only: the parse-time provenance check (issue 22)


check_variants()


rule all:
    default_target: True
    input:
        all_targets(),
        report_figure_dirs(),
        bookkeeping_targets(),  # the history pointer, figure manifests, print.html (issue 31)
        provenance_hook,  # no file: every stale artifact is forced, with its reason (issue 22)


onsuccess:
    # the run's last line says where the report is: printed at exit, after Snakemake's own summary
    import atexit

    atexit.register(_say_where_the_report_is)
