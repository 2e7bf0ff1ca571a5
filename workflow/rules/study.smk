# Speed–accuracy study (issue #7), its own target: `snakemake --cores 2 study`. The study's
# designs (config `study:`) on top of the selected preset, over a resolution series, and at
# the coarsest spacing over time-step factors and PPE tolerances; one simulation per case
# and design with the `simulate` rule's script, threads and benchmark:
#
#   results/{preset}/study/{design}/{case}/scene.yaml, particles.nc, gauges.nc,
#       simulate.log, benchmark.tsv    (case: dx0.02, dx0.015, dx0.01, dt0.5, tol1e-04 …)
#   results/{preset}/study/speed_accuracy.csv, .md, convergence.csv, pareto.png, .pdf
#
# A case whose scene is exactly a preset's scene of the design (dx0.02 = quick, dx0.01 =
# paper, with the default config) takes that run, results/{P}/{design}/r0/, instead of running
# it again (`study.reuse_runs`, on by default). The cases are planned by
# isph.analysis.study.plan and checked in study_plan.smk, before any job: every case's
# scene must be valid, a bad entry stops with one line naming its key.

include: "study_plan.smk"


localrules:
    study,
    prepare_study_scene,


rule study:
    input:
        study_files(PRESET),


rule prepare_study_scene:
    input:
        "config/designs/{design}.yaml",
    output:
        "results/{preset}/study/{design}/{case}/scene.yaml",
    wildcard_constraints:
        case=STUDY_CASE_PATTERN,
    params:
        overrides=lambda wc: study_overrides(wc.preset, wc.design, wc.case),
    log:
        "results/{preset}/study/{design}/{case}/prepare_scene.log",
    run:
        write_scene(wildcards.design, wildcards.preset, output[0], log[0],
                    extra=params.overrides, case=wildcards.case)


use rule simulate as simulate_study with:
    input:
        scene="results/{preset}/study/{design}/{case}/scene.yaml",
    output:
        particles="results/{preset}/study/{design}/{case}/particles.nc",
        gauges="results/{preset}/study/{design}/{case}/gauges.nc",
    log:
        "results/{preset}/study/{design}/{case}/simulate.log",
    benchmark:
        "results/{preset}/study/{design}/{case}/benchmark.tsv"
    params:
        # the study's CPU times are one thread's: no borrowed cores
        cores=lambda wildcards, threads: threads,
        share_folder=CORE_SHARE_FOLDER,
    wildcard_constraints:
        case=STUDY_CASE_PATTERN,


rule study_analyse:
    input:
        gauges=lambda wc: [f"{r['dir']}/gauges.nc" for r in study_runs(wc.preset)],
        particles=lambda wc: [f"{r['dir']}/particles.nc" for r in study_runs(wc.preset)],
        scenes=lambda wc: [f"{r['dir']}/scene.yaml" for r in study_runs(wc.preset)],
    output:
        csv=report(
            "results/{preset}/study/speed_accuracy.csv",
            caption="../report/study.rst",
            category="Speed and accuracy",
            labels={"table": "cases (CSV)"},
        ),
        md=report(
            "results/{preset}/study/speed_accuracy.md",
            caption="../report/study.rst",
            category="Speed and accuracy",
            labels={"table": "cases (Markdown)"},
        ),
        convergence=report(
            "results/{preset}/study/convergence.csv",
            caption="../report/study_convergence.rst",
            category="Speed and accuracy",
            labels={"table": "convergence"},
        ),
        png=report(
            "results/{preset}/study/pareto.png",
            caption="../report/study_pareto.rst",
            category="Speed and accuracy",
            labels={"figure": "Pareto front"},
        ),
        pdf="results/{preset}/study/pareto.pdf",
    params:
        runs=lambda wc: study_runs(wc.preset),
        cases=lambda wc: [c.to_dict() for c in study_cases(wc.preset).values()],
        designs=STUDY["designs"],
        baseline=config["baseline"],
        analysis=config["analysis"],
        dpi=config["figures"]["dpi"],
    log:
        "results/{preset}/study/study.log",
    resources:
        mem_mb=2000,
        runtime=10,
    conda:
        "../envs/isph.yaml"
    script:
        "../scripts/study.py"
