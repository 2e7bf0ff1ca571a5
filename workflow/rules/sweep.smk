# Parametric design studies (config `sweeps:`), their own target: `snakemake --cores 2
# sweep` runs every point of every sweep with the selected preset and its repeats:
#   results/{preset}/sweeps/{sweep}/{point}/r{repeat}/scene.yaml, particles.nc, gauges.nc
# (a point whose scene is the design's as it stands takes the design's own run), then
#   results/{preset}/sweeps/{sweep}.csv   one row per point: parameter values, volume with
#                                         its 95 % interval, ISPH and EurOtop q, increase
#                                         over the compared design with its interval
#   results/{preset}/sweeps/{sweep}.png, .pdf   volume against the parameter, EurOtop beside


include: "sweep_plan.smk"


localrules:
    sweep,
    prepare_sweep_scene,


wildcard_constraints:
    sweep=_alternatives(list(SWEEPS)) if SWEEPS else "(?!)",


rule sweep:
    input:
        sweep_files(PRESET),


rule prepare_sweep_scene:
    input:
        lambda wc: f"config/designs/{sweep_point(wc.preset, wc.sweep, wc.point).design}.yaml",
    output:
        "results/{preset}/sweeps/{sweep}/{point}/r{repeat}/scene.yaml",
    params:
        values=lambda wc: sweep_point(wc.preset, wc.sweep, wc.point).values,
    log:
        "results/{preset}/sweeps/{sweep}/{point}/r{repeat}/prepare_scene.log",
    run:
        write_sweep_scene(wildcards.preset, wildcards.sweep, wildcards.point,
                          int(wildcards.repeat), output[0], log[0])


use rule simulate as simulate_sweep with:
    input:
        scene="results/{preset}/sweeps/{sweep}/{point}/r{repeat}/scene.yaml",
    output:
        particles="results/{preset}/sweeps/{sweep}/{point}/r{repeat}/particles.nc",
        gauges="results/{preset}/sweeps/{sweep}/{point}/r{repeat}/gauges.nc",
    log:
        "results/{preset}/sweeps/{sweep}/{point}/r{repeat}/simulate.log",
    benchmark:
        "results/{preset}/sweeps/{sweep}/{point}/r{repeat}/benchmark.tsv"


rule sweep_analyse:
    input:
        gauges=lambda wc: sweep_run_files(wc.preset, wc.sweep, "gauges.nc"),
        scenes=lambda wc: sweep_run_files(wc.preset, wc.sweep, "scene.yaml"),
    output:
        csv=report(
            "results/{preset}/sweeps/{sweep}.csv",
            caption="../report/sweep.rst",
            category="Sweeps",
            labels={"table": "{sweep} (CSV)"},
        ),
        png=report(
            "results/{preset}/sweeps/{sweep}.png",
            caption="../report/sweep.rst",
            category="Sweeps",
            labels={"figure": "{sweep}"},
        ),
        pdf="results/{preset}/sweeps/{sweep}.pdf",
    params:
        spec=lambda wc: SWEEPS[wc.sweep],
        runs=lambda wc: sweep_runs(wc.preset, wc.sweep),
        points=lambda wc: [pt.name for pt in sweep_plan(wc.preset, wc.sweep)[0]],
        comparisons=lambda wc: {k: v.name for k, v in sweep_plan(wc.preset, wc.sweep)[1].items()},
        repeats=lambda wc: repeats(wc.preset),
        eurotop={d["name"]: d["eurotop"] for d in DESIGNS},
        analysis=config["analysis"],
        dpi=config["figures"]["dpi"],
    log:
        "results/{preset}/sweeps/{sweep}.log",
    resources:
        mem_mb=2000,
        runtime=10,
    conda:
        "../envs/isph.yaml"
    script:
        "../scripts/sweep.py"
