"""Analysis of ISPH runs for design comparisons (plain numpy/xarray/pandas/matplotlib).

- `overtopping`: the analysis window (one function for every comparison), overtopping
  volume and mean discharge per design, per-wave volumes, the increase over a baseline
  design (SPEC §5).
- `eurotop`: EurOtop (2018) empirical mean discharge for the structure types of SPEC §3.
- `convergence`: observed order, Richardson extrapolation and the grid convergence index.
- `study`: the speed–accuracy study: its cases, their cost and error, GCI per quantity, the
  Pareto front.
- `figures`: every figure: the paper's (set-ups, particle fields, overtopping history,
  gauges), the study's Pareto figure and the sweeps'.
- `reflection`: incident and reflected regular waves from several gauges (Goda & Suzuki).
- `scheduler`: which dask scheduler an analysis computes with.

Nothing here knows about Snakemake; the workflow's scripts call these functions.
"""
