# One simulation per scene file: the solver's own command line, its progress lines in the
# log, Snakemake's benchmark (wall time, memory) beside it.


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
    shell:
        "NUMBA_NUM_THREADS={threads} isph run {input} --out results/scenes/{wildcards.scene}"
        " > {log} 2>&1"
