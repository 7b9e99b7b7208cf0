# Model variants of the Vertigo study (issue 10): config vertigo.variants names each variant and a small
# override of the default vertigo config. The chain is written once (vertigo.smk, modes.smk, the
# validate rule of report.smk), one job per stage for every variant (issue 27):
# results/vertigo/variants/<name>/ holds only the artifacts a variant's overrides change
# (vtolstudy.configcheck.chain.artifact): a variant of the hand-over has its own simulation only, one of
# the hub term identify onward, one of the N_p law everything from identify_propulsion. The ablation
# table (results/vertigo/variants/ablation.nc, every variant's validation table side by side) is
# written by the validate job, after the tables (workflow/scripts/variants_ablation.py); this file
# holds no rule any more.
