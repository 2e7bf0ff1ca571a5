# ISPH wave-overtopping design comparison (SPEC §5).
#
#   snakemake --cores 2                      the designs of config/config.yaml, default preset
#   snakemake --cores 2 --config preset=paper
#   snakemake --cores 2 validation           the validation scenes of config/scenes/
#   snakemake --cores 2 study                the speed-accuracy study of config `study:`
#   snakemake --cores 2 sweep                the parametric sweeps of config `sweeps:`
#   snakemake --report results/report.html   figures and table with captions
#
# Stages: scenes (design + preset [+ repeat seed] -> scene.yaml) -> simulate -> analyse ->
# figures.

from snakemake.utils import min_version

min_version("9.0")


configfile: "config/config.yaml"


include: "workflow/rules/common.smk"


report: "workflow/report/workflow.rst"


localrules:
    all,
    validation,
    prepare_scene,


rule all:
    default_target: True
    input:
        summary_files(PRESET),
        figure_files(PRESET),


include: "workflow/rules/scenes.smk"
include: "workflow/rules/simulate.smk"
include: "workflow/rules/analyse.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/study.smk"
include: "workflow/rules/sweep.smk"
