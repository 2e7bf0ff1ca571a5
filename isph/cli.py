"""Command line: ``isph run SCENE.yaml --out DIR``.

Exit status: 0 on success; 2 for a bad scene or arguments (one line naming the field);
3 when the run became unstable (one line with step, time and cause). In both failure
cases no complete-looking output is left in DIR.
"""

import argparse
import logging
import sys

from . import __version__

log = logging.getLogger("isph")


def _parser():
    p = argparse.ArgumentParser(prog="isph", description=__doc__.splitlines()[0])
    p.add_argument("--version", action="version", version=f"isph {__version__}")
    sub = p.add_subparsers(dest="command", required=True)
    run = sub.add_parser("run", help="run one scene and write particles.nc and gauges.nc")
    run.add_argument("scene", help="scene file (YAML)")
    run.add_argument("--out", required=True, help="output folder")
    run.add_argument("--quiet", action="store_true", help="no progress output")
    run.add_argument("--resume", action="store_true",
                     help="continue from the last checkpoint in --out (or start if none)")
    run.add_argument("--keep-checkpoint", action="store_true",
                     help="keep the last checkpoint after the run has finished")
    run.add_argument("--share-cores", metavar="FOLDER",
                     help="share the machine's cores (up to NUMBA_NUM_THREADS) with the "
                          "other runs that name FOLDER: take the ones they leave idle")
    return p


def run(scene_path, out_dir, progress=True, resume=False, keep_checkpoint=False,
        share_cores=None):
    """Run a scene file into ``out_dir``; returns the finished `Simulation`.

    With ``resume``, continue from the last checkpoint in ``out_dir`` if there is one.
    With ``share_cores`` (a folder), the run's thread count follows the cores the other
    runs sharing that folder leave idle (`isph.core_share`); the result is the same.
    """
    import contextlib

    from . import io
    from .core_share import CoreShare
    from .scene import load
    from .simulation import Simulation

    io.clear_outputs(out_dir)  # an earlier run's: a bad scene leaves none of them behind
    scene = load(scene_path)
    sim = Simulation(scene, progress=progress)
    ckpt = io.latest_checkpoint(out_dir) if resume else None
    if ckpt is not None:
        sim.restore(io.load_state(ckpt))
        log.info("resuming %s from t=%.4f s (step %d)", scene.name, sim.t, sim.n_steps)
    elif resume:
        log.info("no checkpoint in %s: starting from t=0", out_dir)
    writer = io.RunWriter(out_dir, scene, sim.particles, resume_from=ckpt)
    share = CoreShare(share_cores) if share_cores else None
    try:
        with share or contextlib.nullcontext():
            every = [(share.every_s, share.update)] if share else []
            sim.run(writer, checkpoint=lambda s: writer.checkpoint(s.state()), every=every)
    except BaseException:
        writer.abort()
        raise
    try:
        writer.finish(sim.metadata(), keep_checkpoint=keep_checkpoint)
    except BaseException:
        writer.abort()
        raise
    return sim


def main(argv=None):
    args = _parser().parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="%(asctime)s isph: %(message)s",
                        datefmt="%H:%M:%S", stream=sys.stderr)
    from .scene import SceneError
    from .simulation import InstabilityError

    try:
        sim = run(args.scene, args.out, progress=not args.quiet, resume=args.resume,
                  keep_checkpoint=args.keep_checkpoint, share_cores=args.share_cores)
    except SceneError as exc:
        print(f"isph: error: {exc}", file=sys.stderr)
        return 2
    except InstabilityError as exc:
        print(f"isph: unstable: {exc}", file=sys.stderr)
        return 3
    meta = sim.metadata()
    if not args.quiet:
        print(f"isph: {args.scene}: {meta['n_steps']} steps in {meta['wall_time_s']:.1f} s "
              f"-> {args.out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
