# ISPH wave-overtopping workflow.
#
# Until the design-comparison workflow lands, `snakemake --cores 2` runs every validation
# scene in config/scenes/ (still water, dam break) into results/scenes/{scene}/.

from pathlib import Path

SCENES = sorted(p.stem for p in Path("config/scenes").glob("*.yaml"))


include: "workflow/rules/scenes.smk"


rule all:
    input:
        expand("results/scenes/{scene}/particles.nc", scene=SCENES),
        expand("results/scenes/{scene}/gauges.nc", scene=SCENES),
