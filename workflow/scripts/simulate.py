"""Snakemake script of rule `simulate`: `isph run scene.yaml --out DIR` on the job's
threads, with the solver's progress lines in the log. Where ``params.cores`` exceeds the
job's threads, numba's pool is that large and the run shares the cores with the other
simulations of the machine (`isph run --share-cores`): it starts on its threads and takes
the cores they leave idle.

A run that was killed leaves its last checkpoint in DIR/checkpoint/; the next attempt
continues from it (``--resume``) if it belongs to the same scene, and starts afresh
otherwise."""

import os
import shutil
import sys
from pathlib import Path


def checkpoint_matches(out_dir, scene):
    """Whether the last checkpoint in ``out_dir`` was written by a run of ``scene``."""
    import netCDF4

    from isph import io

    folder = io.latest_checkpoint(out_dir)
    if folder is None:
        return False
    try:
        with netCDF4.Dataset(folder / "gauges.nc") as ds:
            return ds.getncattr("scene") == scene.to_yaml()
    except (OSError, AttributeError):
        return False


def main():
    cores = max(int(snakemake.params.cores), snakemake.threads)
    os.environ["NUMBA_NUM_THREADS"] = str(cores)  # before numba is imported
    from isph import cli
    from isph.scene import load

    scene_path = snakemake.input.scene
    out_dir = Path(snakemake.output.gauges).parent
    args = ["run", scene_path, "--out", str(out_dir)]
    if cores > snakemake.threads:
        args += ["--share-cores", snakemake.params.share_folder]
    if checkpoint_matches(out_dir, load(scene_path)):
        args.append("--resume")
    elif (out_dir / "checkpoint").exists():
        shutil.rmtree(out_dir / "checkpoint")
    with open(snakemake.log[0], "w", buffering=1) as log:
        sys.stdout = sys.stderr = log
        print(f"simulate: isph {' '.join(args)} with NUMBA_NUM_THREADS="
              f"{os.environ['NUMBA_NUM_THREADS']} (job threads {snakemake.threads})",
              flush=True)
        sys.argv = ["isph", *args]  # the command the outputs' history attribute records
        status = cli.main(args)
    sys.stdout, sys.stderr = sys.__stdout__, sys.__stderr__
    if status != 0:
        sys.exit(f"isph run failed with exit status {status}; see {snakemake.log[0]}")


if __name__ == "__main__":
    main()
