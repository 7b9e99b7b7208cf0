# vtolstudy: reproduction of two VTOL flight-dynamics studies.
# Entry point: config, validation, includes, rule all.  See docs/architecture.md.
from snakemake.utils import validate, min_version

min_version("9.0")


configfile: "config/config.yaml"


validate(config, "workflow/schemas/config.schema.yaml")


include: "workflow/rules/common.smk"
include: "workflow/rules/data.smk"
include: "workflow/rules/vertigo.smk"
include: "workflow/rules/ducted.smk"
include: "workflow/rules/modes.smk"
include: "workflow/rules/uq.smk"
include: "workflow/rules/report.smk"
include: "workflow/rules/variants.smk"
include: "workflow/rules/history.smk"


check_variants()


rule all:
    default_target: True
    input:
        all_targets(),
