# Analysis of all designs of a preset together (xarray + dask, open_mfdataset over their
# gauges.nc): overtopping volume over one shared window, mean discharge, per-wave volumes,
# the increase over the baseline beside the paper's and Liu et al.'s, and the EurOtop
# estimate -> results/{preset}/summary/overtopping.csv (SPEC §5), .md and per_wave.csv;
# the wave each design was tested with (incident and reflected at the toe, mean level,
# against Fenton's wave) -> waves.csv.


rule analyse:
    input:
        gauges=expand("results/{{preset}}/{variant}/gauges.nc", variant=DESIGN_NAMES),
        scenes=expand("results/{{preset}}/{variant}/scene.yaml", variant=DESIGN_NAMES),
    output:
        csv=report(
            "results/{preset}/summary/overtopping.csv",
            caption="../report/summary.rst",
            category="Overtopping",
            labels={"table": "summary (CSV)"},
        ),
        md=report(
            "results/{preset}/summary/overtopping.md",
            caption="../report/summary.rst",
            category="Overtopping",
            labels={"table": "summary (Markdown)"},
        ),
        per_wave=report(
            "results/{preset}/summary/per_wave.csv",
            caption="../report/per_wave.rst",
            category="Overtopping",
            labels={"table": "per-wave volumes"},
        ),
        waves=report(
            "results/{preset}/summary/waves.csv",
            caption="../report/waves.rst",
            category="Waves",
            labels={"table": "incident wave and mean level"},
        ),
    params:
        designs=DESIGNS,
        baseline=config["baseline"],
        analysis=config["analysis"],
        scheduler=config["dask"]["scheduler"],
    log:
        "results/{preset}/summary/analyse.log",
    threads: config["threads"]["analyse"]
    resources:
        mem_mb=4000,
        runtime=30,
    conda:
        "../envs/isph.yaml"
    script:
        "../scripts/analyse.py"
