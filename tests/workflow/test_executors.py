"""The workflow through Snakemake's executor plugins rather than its local executor: the
test preset's jobs submitted to a local cluster (snakemake-executor-plugin-cluster-generic
with profiles/local-cluster/: every job a separate process, in a session of its own), and
the SLURM profile (profiles/slurm/, snakemake-executor-plugin-slurm) planned with a dry
run."""

import re
import shutil
import time

import numpy as np
import pandas as pd
import pytest
import yaml

from isph.analysis.overtopping import SUMMARY_COLUMNS
from isph.io import open_dataset

from .helpers import ROOT, snakemake, workflow_copy

DESIGNS = ["porous", "vertical", "sloping"]
SUMMARY = "results/test/summary/overtopping.csv"
# the test preset for one simulated second instead of two and one repeat, to keep the
# test cheap
SHORTER = ("presets: {test: {dx: 0.04, duration: 1.0, output_interval: 0.1, "
           "gauge_interval: 0.02, repeats: 1}}")
# the jobs of the summary target that are not localrules: each is submitted
CLUSTER_JOBS = {"simulate": 3, "analyse": 1}


def rule_blocks(output):
    """[(rule or localrule line, {field: value})] of the jobs Snakemake prints."""
    blocks = []
    for line in output.splitlines():
        m = re.match(r"^(local)?rule (\w+):$", line)
        if m:
            blocks.append(((m.group(1) or "") + "rule", m.group(2), {}))
        elif blocks and re.match(r"^    \w+: ", line):
            key, _, value = line.strip().partition(": ")
            blocks[-1][2][key] = value
    return blocks


def resources(value):
    """{name: value} of a job's printed ``resources:`` line."""
    return dict(item.split("=", 1) for item in value.split(", "))


@pytest.fixture(scope="module")
def cluster_run(tmp_path_factory):
    """The summary of the test preset, shortened to 1 s, run with `--profile
    profiles/local-cluster`."""
    wf = workflow_copy(tmp_path_factory.mktemp("cluster") / "wf")
    shutil.copytree(ROOT / "profiles", wf / "profiles")
    start = time.perf_counter()
    (wf / "shorter.yaml").write_text(SHORTER)
    proc = snakemake(SUMMARY, "--profile", "profiles/local-cluster", "--configfile",
                     "config/test/config.yaml", "shorter.yaml", cwd=wf)
    assert proc.returncode == 0, proc.output
    return wf, proc, time.perf_counter() - start


def test_every_job_ran_as_a_separate_process_of_the_local_cluster(cluster_run):
    wf, proc, _ = cluster_run
    submitted = re.findall(r"Submitted job (\d+) with external jobid '(job\.\w+)'",
                           proc.output)
    assert len(submitted) == sum(CLUSTER_JOBS.values()), proc.output
    jobs = wf / ".snakemake/local-cluster"
    ids = [job_id for _, job_id in submitted]
    pids = {int((jobs / f"{i}.pid").read_text()) for i in ids}
    assert len(pids) == len(ids)  # one process each
    for i in ids:
        assert (jobs / f"{i}.exit").read_text() == "0\n"
    # each job script ran Snakemake again in its own process, for its one rule
    logs = [(jobs / f"{i}.log").read_text() for i in ids]
    ran = sorted(re.search(r"^(?:local)?rule (\w+):$", log, re.M).group(1) for log in logs)
    assert ran == sorted(r for r, n in CLUSTER_JOBS.items() for _ in range(n))
    blocks = rule_blocks(proc.output)
    assert sorted(name for kind, name, _ in blocks if kind == "localrule") == \
        ["prepare_scene"] * 3
    # a cluster job keeps the threads it was given: no cores borrowed
    for name in DESIGNS:
        log = (wf / f"results/test/{name}/r0/simulate.log").read_text()
        assert "with NUMBA_NUM_THREADS=1 (job threads 1)" in log
        assert "--share-cores" not in log


def test_the_cluster_run_gives_the_summary_of_its_gauge_records(cluster_run):
    wf, _, _ = cluster_run
    table = pd.read_csv(wf / SUMMARY)
    assert list(table.columns) == ["design", "variant"] + list(SUMMARY_COLUMNS)[1:]
    assert list(table["design"]) == DESIGNS and list(table["variant"]) == DESIGNS
    for _, row in table.iterrows():
        run = wf / "results/test" / row["design"] / "r0"
        assert yaml.safe_load((run / "scene.yaml").read_text())["duration"] == 1.0
        with open_dataset(run / "gauges.nc") as g:
            t, v = g.time.values, g.overtopping_volume.values
        assert t[-1] == pytest.approx(1.0, abs=1e-12)
        t0, t1 = row["window_start_s"], row["window_end_s"]
        expected = np.interp(t1, t, v) - np.interp(t0, t, v)
        assert row["overtopping_volume_m2"] == pytest.approx(expected, abs=1e-12)


def test_the_slurm_profile_plans_the_test_preset():
    proc = snakemake("-n", "--forceall", "--profile", "profiles/slurm", "--configfile",
                     "config/test/config.yaml")
    assert proc.returncode == 0, proc.output
    assert "Using profile profiles/slurm" in proc.output
    planned = {}
    for _, name, fields in rule_blocks(proc.output):
        planned[name] = planned.get(name, 0) + 1
        if name in ("simulate", "analyse", "figures"):
            res = resources(fields["resources"])
            assert res["slurm_account"] == "YOUR_ACCOUNT", name
            assert res["slurm_partition"] == "YOUR_PARTITION", name
            expected = {"simulate": ("4000", "720"), "analyse": ("8000", "30"),
                        "figures": ("8000", "60")}[name]
            assert (res["mem_mb"], res["runtime"]) == expected, name
    # the test preset's two repeats of each design
    assert planned == {"prepare_scene": 6, "simulate": 6, "analyse": 1, "figure_setups": 1,
                       "figures": 1, "all": 1}
