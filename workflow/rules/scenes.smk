# Scenes: each design's scene file with the preset's overrides applied, validated and
# written out as the scene the simulation runs, once per repeat (r0 as drawn, repeat k
# with seed k: its fluid lattice perturbed by at most 0.01 dx). Also the validation scenes of
# config/scenes/ (still water, dam break, flume), a separate target: `snakemake validation`.


rule prepare_scene:
    input:
        "config/designs/{design}.yaml",
    output:
        "results/{preset}/{design}/r{repeat}/scene.yaml",
    params:
        overrides=lambda wc: preset_overrides(wc.preset),
    log:
        "results/{preset}/{design}/r{repeat}/prepare_scene.log",
    run:
        write_scene(wildcards.design, wildcards.preset, output[0], log[0],
                    repeat=int(wildcards.repeat))


rule run_scene:
    input:
        "config/scenes/{scene}.yaml",
    output:
        particles="results/scenes/{scene}/particles.nc",
        gauges="results/scenes/{scene}/gauges.nc",
    log:
        "results/scenes/{scene}/run.log",
    benchmark:
        "results/scenes/{scene}/benchmark.tsv"
    threads: 1
    conda:
        "../envs/isph.yaml"
    shell:
        "NUMBA_NUM_THREADS={threads} isph run {input} --out results/scenes/{wildcards.scene}"
        " > {log} 2>&1"


rule validation:
    input:
        expand("results/scenes/{scene}/particles.nc", scene=VALIDATION_SCENES),
        expand("results/scenes/{scene}/gauges.nc", scene=VALIDATION_SCENES),
