"""Command line: ``isph run SCENE.yaml --out DIR``.

Exit status: 0 on success; 2 for a bad scene or arguments (one line naming the field);
3 when the run became unstable (one line with step, time and cause). In both failure
cases no complete-looking output is left in DIR.
"""

import argparse
import logging
import sys

from . import __version__


def _parser():
    p = argparse.ArgumentParser(prog="isph", description=__doc__.splitlines()[0])
    p.add_argument("--version", action="version", version=f"isph {__version__}")
    sub = p.add_subparsers(dest="command", required=True)
    run = sub.add_parser("run", help="run one scene and write particles.nc and gauges.nc")
    run.add_argument("scene", help="scene file (YAML)")
    run.add_argument("--out", required=True, help="output folder")
    run.add_argument("--quiet", action="store_true", help="no progress output")
    return p


def run(scene_path, out_dir, progress=True):
    """Run a scene file into ``out_dir``; returns the finished `Simulation`."""
    from .io import RunWriter
    from .scene import load
    from .simulation import Simulation

    scene = load(scene_path)
    sim = Simulation(scene, progress=progress)
    writer = RunWriter(out_dir, scene, sim.particles)
    try:
        sim.run(writer)
    except BaseException:
        writer.abort()
        raise
    writer.finish(sim.metadata())
    return sim


def main(argv=None):
    args = _parser().parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="%(asctime)s isph: %(message)s",
                        datefmt="%H:%M:%S", stream=sys.stderr)
    from .scene import SceneError
    from .simulation import InstabilityError

    try:
        sim = run(args.scene, args.out, progress=not args.quiet)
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
