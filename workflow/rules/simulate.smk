# One simulation per design, preset and repeat: results/{preset}/{design}/r{repeat}/
# particles.nc and gauges.nc, the solver's progress lines in simulate.log, Snakemake's
# benchmark (wall time, memory) in benchmark.tsv. `threads` becomes NUMBA_NUM_THREADS, so --cores 2 with one
# thread per job runs two designs side by side without oversubscribing the cores.


rule simulate:
    input:
        scene="results/{preset}/{design}/r{repeat}/scene.yaml",
    output:
        particles="results/{preset}/{design}/r{repeat}/particles.nc",
        gauges="results/{preset}/{design}/r{repeat}/gauges.nc",
    log:
        "results/{preset}/{design}/r{repeat}/simulate.log",
    benchmark:
        "results/{preset}/{design}/r{repeat}/benchmark.tsv"
    threads: config["threads"]["simulate"]
    resources:
        mem_mb=2000,
        runtime=60,
    conda:
        "../envs/isph.yaml"
    script:
        "../scripts/simulate.py"
