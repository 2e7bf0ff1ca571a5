import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).parents[2]


@pytest.mark.skipif(shutil.which("snakemake") is None, reason="snakemake not installed")
def test_dry_run_plans_every_scene():
    proc = subprocess.run(["snakemake", "-n", "--cores", "2", "--forceall"], cwd=ROOT,
                          capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    scenes = sorted(p.stem for p in (ROOT / "config" / "scenes").glob("*.yaml"))
    for scene in scenes:
        assert f"results/scenes/{scene}/particles.nc" in proc.stdout
    # the job table counts one run_scene job per scene
    assert ["run_scene", str(len(scenes))] in [line.split() for line in proc.stdout.splitlines()]
