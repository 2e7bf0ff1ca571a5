# Analysis of all designs and repeats of a preset together (xarray + dask, open_mfdataset
# over each repeat's gauges.nc): overtopping volume over one shared window with its 95 %
# interval, mean discharge, per-wave volumes of every repeat, the increase over the
# baseline with its paired interval beside the paper's and Liu et al.'s, and the EurOtop
# estimate -> results/{preset}/summary/overtopping.csv (SPEC §5), .md and per_wave.csv;
# the wave each design was tested with (incident and reflected at the toe, mean level,
# against Fenton's wave) -> waves.csv.


rule analyse:
    input:
        gauges=lambda wc: run_files(wc.preset, "gauges.nc"),
        scenes=lambda wc: run_files(wc.preset, "scene.yaml"),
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
        repeats=lambda wc: repeats(wc.preset),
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
