"""Snakemake script of rule `figure_setups`: Fig. 1, the set-up of every design."""

from pathlib import Path

from isph import scene as isph_scene
from isph.analysis import figures


def main():
    scenes = {name: isph_scene.load(p)
              for name, p in zip(snakemake.params.names, snakemake.input.scenes)}
    fig = figures.plot_setups(scenes, snakemake.params.window)
    figures.save(fig, snakemake.output.setups, dpi=snakemake.params.dpi)
    Path(snakemake.log[0]).write_text(f"Fig. 1: {len(scenes)} designs\n")


if __name__ == "__main__":
    main()
