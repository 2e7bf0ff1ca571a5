# Figures -> results/{preset}/figures/, PNG for viewing and PDF for papers: Fig. 1 the
# set-ups (from the scenes alone), then the particle fields of every design (repeat r0) (velocity,
# pressure, turbulence at wave interaction and overtopping, shared colour scales), the
# overtopping history (with the per-wave intervals over all repeats) and the gauge and
# probe records.


rule figure_setups:
    input:
        scenes=lambda wc: run_files(wc.preset, "scene.yaml", repeat=0),
    output:
        **figure_outputs(["setups"]),
    params:
        names=DESIGN_NAMES,
        window=config["figures"]["window"],
        dpi=config["figures"]["dpi"],
    log:
        "results/{preset}/figures/setups.log",
    conda:
        "../envs/isph.yaml"
    script:
        "../scripts/figure_setups.py"


rule figures:
    input:
        particles=lambda wc: run_files(wc.preset, "particles.nc", repeat=0),
        gauges=lambda wc: run_files(wc.preset, "gauges.nc", repeat=0),
        scenes=lambda wc: run_files(wc.preset, "scene.yaml", repeat=0),
        summary="results/{preset}/summary/overtopping.csv",
        per_wave="results/{preset}/summary/per_wave.csv",
        waves="results/{preset}/summary/waves.csv",
    output:
        **figure_outputs([k for k in FIGURE_STEMS if k != "setups"]),
        instants="results/{preset}/figures/instants.csv",
    params:
        names=DESIGN_NAMES,
        baseline=config["baseline"],
        kinds=FIELD_KINDS,
        window=config["figures"]["window"],
        dpi=config["figures"]["dpi"],
    log:
        "results/{preset}/figures/figures.log",
    resources:
        mem_mb=4000,
        runtime=30,
    conda:
        "../envs/isph.yaml"
    script:
        "../scripts/figures.py"
