"""netCDF writers and readers (the only module that knows about netCDF).

`RunWriter` streams a run to ``DIR/particles.nc`` and ``DIR/gauges.nc`` (SPEC §4): each
snapshot is appended as it is taken, so memory does not grow with the run. Both files
are written under temporary names (``*.nc.part``) and renamed only by `finish`, so a run
that fails or is killed leaves nothing that looks complete. `open_run`, `open_gauges`
and `open_dataset` read runs back as xarray datasets.

Time is simulated time in seconds from the start of the run. CF asks for the units of a
time coordinate as ``<unit> since <epoch>``, so the files say ``TIME_UNITS`` (seconds
since a nominal reference, `TIME_REFERENCE`): the reference date is a convention, not
the calendar time of the run. The readers here open with ``decode_times=False``, so the
time coordinate stays float seconds of simulated time (not datetimes); open the files
with them, not with a bare ``xr.open_dataset``.

Checkpoints live in ``DIR/checkpoint/``: each is a folder named by its step number with a
copy of both partial files (synced first) and ``state.npz`` (the solver state, float64);
``DIR/checkpoint/LATEST`` names the last complete one and is written last, by an atomic
rename, so a run killed while checkpointing still has the previous checkpoint.
"""

import os
import platform
import shlex
import shutil
import sys
from datetime import datetime, timezone
from pathlib import Path

import netCDF4
import numpy as np

from . import __version__
from .particles import KIND_NAMES, STATUS_NAMES

PARTICLE_VARS = {
    "x": ("m", "horizontal position (positive landward)"),
    "z": ("m", "vertical position (positive up)"),
    "u": ("m s-1", "horizontal velocity"),
    "w": ("m s-1", "vertical velocity"),
    "p": ("Pa", "pressure"),
    "rho": ("kg m-3", "summation density"),
    "nu_t": ("m2 s-1", "SPS eddy viscosity"),
}


GAUGE_BLOCK = 100  # gauge samples written to the file at a time (1 s at the usual 10 ms)

# the nominal epoch of the time coordinate: t = 0 of every run, not a calendar date
TIME_REFERENCE = "2000-01-01 00:00:00"
TIME_UNITS = f"seconds since {TIME_REFERENCE}"


def _describe_time(var):
    """CF attributes of a ``time`` variable: simulated seconds since a nominal epoch."""
    var.units = TIME_UNITS
    var.calendar = "standard"
    var.standard_name = "time"
    var.axis = "T"
    var.long_name = "simulated time (seconds from the start of the run)"
    var.comment = (f"Simulated time, not calendar time: t = 0 is the start of the run and "
                   f"the reference date {TIME_REFERENCE} in the units is nominal (CF "
                   f"requires one). Read the values as float seconds, e.g. with "
                   f"xarray's decode_times=False (isph.io.open_run).")


def command_line():
    """The command line of this process as one shell-quoted string, the program by its
    file name (``isph run scene.yaml --out DIR``)."""
    argv = sys.argv or [""]
    return shlex.join([Path(argv[0]).name or "python", *argv[1:]])


def history_line(action, command=None):
    """One line of the CF ``history`` attribute: ``<UTC time>: <action> (command:
    <command>)``, the time to the second in ISO 8601, the command this process's
    `command_line` unless given."""
    now = datetime.now(timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")
    return f"{now}: {action} (command: {command or command_line()})"


def _flag_attrs(var, names, long_name):
    var.flag_values = np.arange(len(names), dtype=np.int8)
    var.flag_meanings = " ".join(names)
    var.long_name = long_name


def _flume_level_variable(ds):
    """The gauges file's ``flume_level(time)`` (`isph.diagnostics.flume_level`)."""
    v = ds.createVariable("flume_level", "f8", ("time",), fill_value=np.nan)
    v.units = "m"
    v.long_name = ("mean water level of the flume from its water, about the still-water "
                   "level: the absorbing paddle's drift times the depth at its face, less "
                   "the overtopped water not yet pumped back, over the still-water "
                   "surface's length")


class RunWriter:
    """Streams one run's particles and gauges to netCDF under temporary names."""

    def __init__(self, out_dir, scene, particles, resume_from=None, command=None):
        """Open both files of a run of ``scene`` in ``out_dir``, afresh or, with
        ``resume_from`` (a checkpoint folder), as that checkpoint left them. ``command``:
        the command line recorded in the ``history`` attribute (default: this process's,
        `command_line`)."""
        self.dir = Path(out_dir)
        self.command = command
        self.dir.mkdir(parents=True, exist_ok=True)
        self.final = output_paths(self.dir)
        self.part = {k: v.with_suffix(".nc.part") for k, v in self.final.items()}
        clear_outputs(self.dir)
        self.n_total = particles.n_total
        self.scene = scene
        self._gauge_buffer = []  # gauge samples not yet written (`gauges`)
        if resume_from is not None:
            for key in self.part:
                shutil.copyfile(Path(resume_from) / f"{key}.nc", self.part[key])
            self.pds = netCDF4.Dataset(self.part["particles"], "a")
            self.gds = netCDF4.Dataset(self.part["gauges"], "a")
            action = (f"isph {__version__} resumed the run of scene '{scene.name}' from "
                      f"checkpoint {Path(resume_from).name}")
            for ds in (self.pds, self.gds):
                _describe_time(ds.variables["time"])  # a checkpoint of an older version
                previous = ds.getncattr("history") if "history" in ds.ncattrs() else ""
                lines = [previous, history_line(action, command)]
                ds.history = "\n".join(line for line in lines if line)
            self.n_gauge_samples = self.gds.variables["time"].shape[0]
            if "flume_level" not in self.gds.variables:  # a checkpoint of an older version
                _flume_level_variable(self.gds)
            self._small_chunk_caches()
        else:
            for path in self.part.values():
                if path.exists():
                    path.unlink()
            self._open_particles(particles)
            self._open_gauges()

    def _common(self, ds, feature):
        ds.Conventions = "CF-1.10"
        ds.featureType = feature
        ds.title = f"ISPH run of scene '{self.scene.name}'"
        ds.scene = self.scene.to_yaml()
        ds.scene_name = self.scene.name
        seed = self.scene.data.get("seed")
        # the repeat's lattice perturbation (-1: none, the lattice as the scene draws it)
        ds.seed = np.int64(-1 if seed is None else seed)
        ds.isph_version = __version__
        ds.platform = f"{platform.system()} {platform.machine()} Python {platform.python_version()}"
        ds.history = history_line(f"isph {__version__} run of scene '{self.scene.name}'",
                                  self.command)

    def _open_particles(self, particles):
        ds = netCDF4.Dataset(self.part["particles"], "w", format="NETCDF4")
        self._common(ds, "trajectory")
        ds.createDimension("time", None)
        ds.createDimension("particle", self.n_total)
        _describe_time(ds.createVariable("time", "f8", ("time",)))
        pid = ds.createVariable("particle", "i8", ("particle",))
        pid.long_name = "particle id"
        pid.cf_role = "trajectory_id"
        pid[:] = np.arange(self.n_total)
        kind = ds.createVariable("kind", "i1", ("particle",))
        _flag_attrs(kind, KIND_NAMES, "particle kind")
        k = np.zeros(self.n_total, np.int8)
        k[particles.ids] = particles.kind
        kind[:] = k
        for name, (units, long_name) in PARTICLE_VARS.items():
            v = ds.createVariable(name, "f4", ("time", "particle"), zlib=True, complevel=4,
                                  chunksizes=(1, self.n_total), fill_value=np.float32(np.nan))
            v.units = units
            v.long_name = long_name
        st = ds.createVariable("status", "i1", ("time", "particle"), zlib=True,
                               chunksizes=(1, self.n_total))
        _flag_attrs(st, STATUS_NAMES, "active; overtopped: crossed the overtopping line (NaN once "
                    "landed behind the structure); left_domain: removed outside the domain")
        self.pds = ds
        self._small_chunk_caches()

    def _small_chunk_caches(self):
        """A snapshot's chunk is written once and never read back: cache one per variable.
        netCDF's default cache (MBs per variable) keeps every chunk written until it
        fills, so a run's memory grew with its number of snapshots."""
        for name in (*PARTICLE_VARS, "status"):
            v = self.pds.variables[name]
            v.set_var_chunk_cache(size=2 * self.n_total * v.dtype.itemsize, nelems=7,
                                  preemption=1.0)

    def _open_gauges(self):
        sc = self.scene
        ds = netCDF4.Dataset(self.part["gauges"], "w", format="NETCDF4")
        self._common(ds, "timeSeries")
        gauges, probes = sc.gauges, sc.probes
        ds.createDimension("time", None)
        ds.createDimension("gauge", len(gauges))
        ds.createDimension("probe", len(probes))
        _describe_time(ds.createVariable("time", "f8", ("time",)))
        gn = ds.createVariable("gauge_name", str, ("gauge",))
        gn.cf_role = "timeseries_id"
        gn.long_name = "wave gauge name"
        gx = ds.createVariable("gauge_x", "f8", ("gauge",))
        gx.units, gx.long_name = "m", "wave gauge position"
        for i, g in enumerate(gauges):
            gn[i] = g.name
            gx[i] = g.x
        pn = ds.createVariable("probe_name", str, ("probe",))
        pn.long_name = "pressure probe name"
        px = ds.createVariable("probe_x", "f8", ("probe",))
        pz = ds.createVariable("probe_z", "f8", ("probe",))
        px.units, px.long_name = "m", "pressure probe horizontal position"
        pz.units, pz.long_name = "m", "pressure probe vertical position"
        for i, p in enumerate(probes):
            pn[i] = p.name
            px[i] = p.x
            pz[i] = p.z
        eta = ds.createVariable("eta", "f4", ("gauge", "time"), fill_value=np.float32(np.nan))
        eta.units, eta.long_name = "m", "free-surface elevation"
        eta.standard_name = "sea_surface_height_above_mean_sea_level"
        eta.coordinates = "gauge_x gauge_name"
        pv = ds.createVariable("p", "f4", ("probe", "time"), fill_value=np.float32(np.nan))
        pv.units, pv.long_name = "Pa", "pressure at the probe"
        pv.coordinates = "probe_x probe_z probe_name"
        ov = ds.createVariable("overtopping_volume", "f8", ("time",))
        ov.units = "m2"
        ov.long_name = "cumulative overtopping volume per metre of crest (m3 per m)"
        orate = ds.createVariable("overtopping_rate", "f8", ("time",))
        orate.units = "m2 s-1"
        orate.long_name = "overtopping discharge per metre of crest"
        ret = ds.createVariable("returned_volume", "f8", ("time",))
        ret.units = "m2"
        ret.long_name = ("cumulative volume of landed overtopping water pumped back into the "
                         "flume at the paddle, per metre of crest (m3 per m)")
        _flume_level_variable(ds)
        self.gds = ds
        self.n_gauge_samples = 0

    def snapshot(self, t, particles, status):
        """Append one snapshot of all particles at time t (s). ``status``: the flag of
        every particle id (`Simulation.status_by_id`)."""
        ds = self.pds
        k = ds.variables["time"].shape[0]
        ds.variables["time"][k] = t
        ids = particles.ids
        for name in PARTICLE_VARS:
            col = np.full(self.n_total, np.nan, np.float32)
            col[ids] = getattr(particles, name)
            ds.variables[name][k, :] = col
        ds.variables["status"][k, :] = status

    def gauges(self, t, eta, probe_p, overtopping_volume=0.0, overtopping_rate=0.0,
               returned_volume=0.0, flume_level=np.nan):
        """Append one sample of the gauges (m), probes (Pa), overtopping, the volume
        returned to the flume and the flume's level from its water (m) at time t. The
        samples are kept in memory and written `GAUGE_BLOCK` at a time (and before every
        checkpoint and at the end): writing each sample to its variables (six, then) took
        about 2 ms, a tenth of a step's cost."""
        self._gauge_buffer.append((t, np.asarray(eta, dtype=float),
                                   np.asarray(probe_p, dtype=float), overtopping_volume,
                                   overtopping_rate, returned_volume, flume_level))
        if len(self._gauge_buffer) >= GAUGE_BLOCK:
            self._write_gauges()

    def _write_gauges(self):
        """Write the buffered gauge samples to the gauges file, as one block."""
        buf = self._gauge_buffer
        if not buf:
            return
        ds = self.gds
        k0 = self.n_gauge_samples
        k1 = k0 + len(buf)
        ds.variables["time"][k0:k1] = [b[0] for b in buf]
        if buf[0][1].size:
            ds.variables["eta"][:, k0:k1] = np.stack([b[1] for b in buf], axis=1)
        if buf[0][2].size:
            ds.variables["p"][:, k0:k1] = np.stack([b[2] for b in buf], axis=1)
        ds.variables["overtopping_volume"][k0:k1] = [b[3] for b in buf]
        ds.variables["overtopping_rate"][k0:k1] = [b[4] for b in buf]
        ds.variables["returned_volume"][k0:k1] = [b[5] for b in buf]
        ds.variables["flume_level"][k0:k1] = [b[6] for b in buf]
        self.n_gauge_samples = k1
        buf.clear()

    def checkpoint(self, state):
        """Save a checkpoint: both partial files as they stand and the solver ``state``."""
        self._write_gauges()
        for ds in (self.pds, self.gds):
            ds.sync()
        root = self.dir / "checkpoint"
        name = f"{int(state['n_steps']):09d}"
        tmp = root / (name + ".tmp")
        if tmp.exists():
            shutil.rmtree(tmp)
        tmp.mkdir(parents=True)
        for key in self.part:
            shutil.copyfile(self.part[key], tmp / f"{key}.nc")
        np.savez(tmp / "state.npz", **state)
        final, k = root / name, 0
        while final.exists():  # a second checkpoint of a step gets a name of its own, so
            k += 1             # that LATEST never names a folder being replaced
            final = root / f"{name}-{k}"
        os.replace(tmp, final)
        (root / "LATEST.tmp").write_text(final.name + "\n")
        os.replace(root / "LATEST.tmp", root / "LATEST")
        for old in root.iterdir():
            if old.is_dir() and old.name != final.name:
                shutil.rmtree(old)

    def finish(self, metadata, keep_checkpoint=False):
        """Write the run's metadata, close and give both files their final names; the
        checkpoints are removed unless ``keep_checkpoint``."""
        self._write_gauges()
        for ds in (self.pds, self.gds):
            for key, value in metadata.items():
                ds.setncattr(key, value)
            ds.close()
        # particles.nc last: a run stopped between the two renames has no particles.nc,
        # so it does not look finished; a failure here leaves neither file
        try:
            for key in ("gauges", "particles"):
                os.replace(self.part[key], self.final[key])
        except BaseException:
            clear_outputs(self.dir)
            raise
        if not keep_checkpoint and (self.dir / "checkpoint").exists():
            shutil.rmtree(self.dir / "checkpoint")

    def abort(self):
        """Close and remove the temporary files (a failed run leaves no outputs)."""
        for ds in (self.pds, self.gds):
            try:
                ds.close()
            except Exception:
                pass
        for path in self.part.values():
            if path.exists():
                path.unlink()


def output_paths(out_dir):
    """The final names of a run's two datasets in ``out_dir``."""
    d = Path(out_dir)
    return {"particles": d / "particles.nc", "gauges": d / "gauges.nc"}


def clear_outputs(out_dir):
    """Remove a run's finished datasets from ``out_dir`` (those of an earlier run there):
    a run that then fails leaves none that look complete."""
    for path in output_paths(out_dir).values():
        if path.exists():
            path.unlink()


def latest_checkpoint(out_dir):
    """The folder of the last complete checkpoint in a run folder, or None."""
    latest = Path(out_dir) / "checkpoint" / "LATEST"
    if not latest.exists():
        return None
    folder = latest.parent / latest.read_text().strip()
    return folder if (folder / "state.npz").exists() else None


def load_state(folder):
    """The solver state saved in a checkpoint folder (dict of arrays)."""
    with np.load(Path(folder) / "state.npz", allow_pickle=False) as data:
        return {k: data[k] for k in data.files}


def open_dataset(path, **kwargs):
    """One file of a run (particles.nc or gauges.nc) as an xarray Dataset, its time
    coordinate float seconds of simulated time (``decode_times=False``; module
    docstring); ``kwargs`` go to ``xr.open_dataset``."""
    import xarray as xr

    kwargs.setdefault("decode_times", False)
    return xr.open_dataset(path, **kwargs)


def open_run(out_dir):
    """The datasets of a finished run: ``(particles, gauges)`` as xarray Datasets, with the
    scene name as a ``design`` coordinate and time in float seconds (`open_dataset`)."""
    out_dir = Path(out_dir)
    particles = open_dataset(out_dir / "particles.nc")
    gauges = open_dataset(out_dir / "gauges.nc")
    name = particles.attrs.get("scene_name", out_dir.name)
    return (particles.assign_coords(design=name), gauges.assign_coords(design=name))


def _with_design(ds):
    name = ds.attrs.get("scene_name") or Path(ds.encoding.get("source", "run")).parent.name
    return ds.expand_dims(design=[name])


def open_gauges(out_dirs, **kwargs):
    """The gauge records of several runs as one dataset (dask-backed), with the designs
    (scene names) along a ``design`` dimension: ``xr.open_mfdataset`` over their
    ``gauges.nc``. The runs share their time coordinate where their gauge intervals
    agree, since every run lands exactly on its sampling times; time is float seconds of
    simulated time (``decode_times=False`` unless ``kwargs`` say otherwise)."""
    import xarray as xr

    kwargs.setdefault("decode_times", False)
    paths = [Path(d) / "gauges.nc" for d in out_dirs]
    return xr.open_mfdataset(paths, combine="nested", concat_dim="design",
                             preprocess=_with_design, data_vars="minimal", coords="minimal",
                             compat="override", join="outer", **kwargs)
