# One simulation per design, preset and repeat: results/{preset}/{design}/r{repeat}/
# particles.nc and gauges.nc, the solver's progress lines in simulate.log, Snakemake's
# benchmark (wall time, memory) in benchmark.tsv. A job starts with `threads` threads, so --cores 2 with
# one thread per job runs two designs side by side without oversubscribing the cores; with
# threads.share_idle_cores a job takes the cores the others leave idle (`isph run
# --share-cores`, up to params.cores: --cores when run locally, its own threads otherwise).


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
    params:
        cores=shared_cores,
        share_folder=CORE_SHARE_FOLDER,
    resources:
        mem_mb=2000,
        runtime=60,
    conda:
        "../envs/isph.yaml"
    script:
        "../scripts/simulate.py"
