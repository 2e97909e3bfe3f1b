"""liqcrit: when has a granular layer with heterogeneous pore pressure lost its strength?

The layer liquefies when a continuous surface separating its two boundaries carries an average
pore pressure at least equal to the applied normal stress sigma_n. This package runs liqcrit's
criteria (the same C++ code as ``liqcrit analyze``) on numpy arrays, xarray objects and files:

    import liqcrit
    ds = liqcrit.analyze("run.nc")                   # an xarray.Dataset, as ``analyze --out``
    rec = liqcrit.surface(p2d, sigma_n=2.4e6, spacing=(0.002, 0.002))
    run = liqcrit.open_run("run.nc")                 # a simulator run as an xarray.Dataset

Every criterion gives, per frame, ``best_average`` (Pa), ``margin`` = (best - sigma_n) / sigma_n,
``effective_stress`` = sigma_n - best (Pa), ``liquefied`` (sigma_n - best <= tolerance sigma_n)
and its geometry. Errors raise ValueError with the command line's one-line messages.
Tutorial: docs/python.md.
"""

import os
import subprocess
import warnings

import numpy as np

from . import _liqcrit

__all__ = ["analyze", "planar", "surface", "open_run", "simulate", "validate", "criteria",
           "DEFAULT_TOLERANCE"]

DEFAULT_TOLERANCE = _liqcrit.default_tolerance

def criteria():
    """The criteria liqcrit knows: a list of dicts (name, summary, rank, always, default,
    sufficient: whether its verdict counts, as the paper's separating-set criteria; p_mean and
    p_max are diagnostics)."""
    return _liqcrit._criteria_table()


def _role(name, coord):
    """The dimension's role as the file readers decide it (C++: io::dimensionRole)."""
    attrs = coord.attrs if coord is not None else {}
    return _liqcrit._dimension_role(str(name), str(attrs.get("axis", "")),
                                    str(attrs.get("standard_name", "")), "positive" in attrs,
                                    str(attrs.get("units", "")))


def _length_factor(units, where):
    return _liqcrit._length_factor(str(units), where)


def _sigma_from_attrs(attrs, where, frames):
    """sigma_n (Pa, one value or one per frame) from ``sigma_n`` and ``sigma_n_units``
    attributes, read by the C++ readers' own code (io::sigmaNFromAttributes)."""
    if "sigma_n" not in attrs:
        return None
    return np.asarray(_liqcrit._sigma_n_from_attrs(
        attrs["sigma_n"], str(attrs.get("sigma_n_units", "")), int(frames),
        f"{where}: attribute 'sigma_n'"), dtype=float)


def _periodic_from_attrs(attrs):
    """The ``periodic`` attribute as the file readers read it (None when absent or unreadable)."""
    return _liqcrit._periodic_from_attr(attrs["periodic"]) if "periodic" in attrs else None


def _source_metadata(da):
    """sigma_n and periodicity of the file a DataArray was opened from (xarray keeps its path in
    ``encoding["source"]``): a variable taken out of a Dataset loses the global attributes."""
    path = da.encoding.get("source") if hasattr(da, "encoding") else None
    if not path or not os.path.isfile(str(path)):
        return None
    try:
        return _liqcrit._file_metadata(str(path), str(da.name) if da.name is not None else "")
    except ValueError:
        return None


def _require_real(dtype, where):
    """TypeError naming the dtype unless it is an integer or floating one (the C++ check, on an
    empty array of that dtype, so that a dask array is not computed for it)."""
    _liqcrit._require_real(np.empty(0, dtype=dtype), where)


def _from_dataarray(da, dims, units, periodic):
    """Frames of a DataArray: (values (nt, nz, [ny,] nx), axes, times, sigma_n, ...)."""
    name = da.name if da.name is not None else "values"
    where = f"DataArray '{name}'"
    _require_real(da.dtype, where)
    roles = {}
    if dims is not None:
        dims = list(dims)
        if len(dims) != da.ndim:
            raise ValueError(f"{where} has {da.ndim} dimensions but {len(dims)} dimension roles "
                             f"were given ({', '.join(dims)})")
        for d, r in zip(da.dims, dims):
            r = {"t": "time", "frame": "time"}.get(r.lower(), r.lower())
            if r not in ("time", "z", "y", "x"):
                raise ValueError(f"dims: '{r}' is not time, z, y or x")
            roles[r] = d
    else:
        for d in da.dims:
            r = _role(d, da.coords[d] if d in da.coords else None)
            if r is None:
                raise ValueError(f"{where}: dimension '{d}' is not recognised as time, z, y or x "
                                 "(rename it, give its coordinate an axis attribute, or pass "
                                 "dims=...)")
            if r in roles:
                raise ValueError(f"{where}: dimensions '{roles[r]}' and '{d}' both read as {r}")
            roles[r] = d
    if "z" not in roles or "x" not in roles:
        raise ValueError(f"{where}: dimensions ({', '.join(map(str, da.dims))}) do not include "
                         "both z and x")
    order = [roles[r] for r in ("time", "z", "y", "x") if r in roles]
    da = da.transpose(*order)
    if "time" not in roles:
        da = da.expand_dims("__frame__")
    axes, flips = {}, []
    for r in ("z", "y", "x"):
        if r not in roles:
            continue
        d = roles[r]
        if d in da.coords:
            c = da.coords[d]
            f = _length_factor(c.attrs.get("units", ""), f"{where}: coordinate '{d}'")
            positive = str(c.attrs.get("positive", "")).strip().lower()
            depth = str(d).lower() == "depth" or str(c.attrs.get("standard_name", "")).lower() \
                .startswith("depth")
            if r == "z" and (positive == "down" or (positive == "" and depth)):
                f = -f
            v = np.asarray(c.values, dtype=float) * f
        else:
            v = np.arange(da.sizes[d], dtype=float) + 0.5
        if v.size > 1 and np.all(np.diff(v) < 0):
            v = v[::-1]
            flips.append(order.index(d) + (0 if "time" in roles else 1))
        axes[r] = np.ascontiguousarray(v)
    values = da.data
    if hasattr(values, "compute"):
        values = values.compute()
    values = np.asarray(values)
    for axis in flips:
        values = np.flip(values, axis=axis)
    # Units of the pressure: the override, else the attribute, else Pa with a warning.
    if units is not None:
        factor = _liqcrit._pressure_factor(units)
    elif str(da.attrs.get("units", "")).strip():
        factor = _liqcrit._pressure_factor(str(da.attrs["units"]))
    else:
        warnings.warn(f"{where} has no units; read as Pa (give units= to override)",
                      stacklevel=3)
        factor = 1.0
    if factor != 1.0:
        values = values * factor
    if values.dtype != np.float64 or not values.flags.c_contiguous:
        values = np.ascontiguousarray(values, dtype=np.float64)
    nt = values.shape[0]
    if "time" in roles and roles["time"] in da.coords:
        t = da.coords[roles["time"]].values
        if np.issubdtype(t.dtype, np.datetime64):
            t = (t - t[0]) / np.timedelta64(1, "s")
        times, has_time = np.asarray(t, dtype=float), True
    else:
        times, has_time = np.full(nt, np.nan), False
    # sigma_n: a sigma_n coordinate (with its units), else the attributes, else the file the
    # DataArray came from; periodic: the argument, else the attribute, else the file, else no.
    sig, source = None, None
    if "sigma_n" in da.coords:
        c = da.coords["sigma_n"]
        s = _sigma_from_attrs({"sigma_n": np.atleast_1d(np.asarray(c.values, dtype=float)),
                               "sigma_n_units": c.attrs.get("units", "")}, where, nt)
    else:
        s = _sigma_from_attrs(da.attrs, where, nt)
        if s is None:
            source = _source_metadata(da)
            if source is not None and len(source["sigma_n"]) in (1, nt):
                s = np.asarray(source["sigma_n"], dtype=float)
    if s is not None:
        sig = np.broadcast_to(np.asarray(s, dtype=float), (nt,))
    px = periodic
    if px is None:
        px = _periodic_from_attrs(da.attrs)
    if px is None:
        source = source if source is not None else _source_metadata(da)
        px = bool(source["periodic_x"]) if source is not None else False
    return dict(values=values, z=axes["z"], y=axes.get("y"), x=axes["x"], periodic_x=px,
                periodic_y=px, times=times, has_time=has_time, sigma_n=sig,
                frame_index=np.arange(nt), variable=str(name), path="", where=where,
                units=str(units if units is not None else da.attrs.get("units", "")).strip(),
                unit_factor=factor)


def _from_numpy(a, spacing, periodic):
    a = np.asarray(a)
    _require_real(a.dtype, "values")
    if a.ndim not in (2, 3):
        raise ValueError(f"values: a numpy array is one frame, (z, x) or (z, y, x); got "
                         f"{a.ndim} dimensions (use an xarray.DataArray for a series)")
    if spacing is None:
        raise ValueError("spacing: give the cell sizes in m, (dz, dx) or (dz, dy, dx), for a "
                         "numpy array")
    axes = _axes(a.shape, tuple(np.atleast_1d(spacing).tolist()))
    values = a if (a.dtype == np.float64 and a.flags.c_contiguous) else \
        np.ascontiguousarray(a, dtype=np.float64)
    p = False if periodic is None else bool(periodic)  # bounded unless said (docs/io.md)
    return dict(values=values[np.newaxis], z=axes[0], y=axes[1] if a.ndim == 3 else None,
                x=axes[-1], periodic_x=p, periodic_y=p, times=np.full(1, np.nan),
                has_time=False, sigma_n=None, frame_index=np.arange(1), variable="values",
                path="", where="values", units="", unit_factor=1.0)


def _frames(obj, *, spacing=None, dims=None, variable=None, units=None, periodic=None,
            frames=None):
    try:
        import xarray as xr
    except ImportError:  # pragma: no cover - xarray is a dependency of the package
        xr = None
    if isinstance(obj, (str, os.PathLike)):
        begin = end = None
        if frames is not None:
            begin, end = (frames.start, frames.stop) if isinstance(frames, slice) else \
                (int(frames), int(frames) + 1)
        r = _liqcrit._read(os.fspath(obj), variable or "", list(dims or []), periodic, units,
                           begin, end)
        for w in r["warnings"]:
            warnings.warn(w, stacklevel=3)
        r["sigma_n"] = np.asarray(r["sigma_n"]) if len(r["sigma_n"]) else None
        r["y"] = np.asarray(r["y"]) if "y" in r else None
        return r
    if xr is not None and isinstance(obj, xr.Dataset):
        names = [v for v in obj.data_vars if obj[v].ndim >= 2]
        if variable is None:
            if len(names) != 1:
                raise ValueError("Dataset: several variables could be the pressure map ("
                                 f"{', '.join(names)}); choose one with variable=")
            variable = names[0]
        da = obj[variable]
        # The file readers read sigma_n (with its units) and periodic from the variable, else
        # from the global attributes: the same here, the pair sigma_n/sigma_n_units together.
        if "sigma_n" not in da.attrs and "sigma_n" in obj.attrs:
            da = da.assign_attrs(sigma_n=obj.attrs["sigma_n"],
                                 sigma_n_units=obj.attrs.get("sigma_n_units", ""))
        if "periodic" not in da.attrs and "periodic" in obj.attrs:
            da = da.assign_attrs(periodic=obj.attrs["periodic"])
        obj = da
    if xr is not None and isinstance(obj, xr.DataArray):
        r = _from_dataarray(obj, dims, units, periodic)
    else:
        r = _from_numpy(obj, spacing, periodic)
        if units is not None:
            r["unit_factor"] = _liqcrit._pressure_factor(units)
            r["units"] = str(units)
            r["values"] = r["values"] * r["unit_factor"]
    if frames is not None:
        sel = frames if isinstance(frames, slice) else slice(int(frames), int(frames) + 1)
        for k in ("values", "times", "frame_index"):
            r[k] = r[k][sel]
        if r["sigma_n"] is not None:
            r["sigma_n"] = r["sigma_n"][sel]
    return r


def _sigma(r, sigma_n):
    nt = r["values"].shape[0]
    if sigma_n is not None:
        if isinstance(sigma_n, str):
            s = _liqcrit._parse_pressure(sigma_n)
        else:
            s = np.asarray(sigma_n)
            _require_real(s.dtype, "sigma_n")
        return np.ascontiguousarray(np.broadcast_to(np.asarray(s, dtype=float), (nt,)))
    if r["sigma_n"] is None or len(r["sigma_n"]) == 0:
        src = r["path"] or r["variable"]
        raise ValueError(f"{src}: no sigma_n in the input (attribute or variable); give sigma_n=")
    return np.ascontiguousarray(np.broadcast_to(np.asarray(r["sigma_n"], dtype=float), (nt,)))


def _warn_plausibility(r, sigma, stacklevel=3):
    """analyze's plausibility warnings (the layer mean above 3 sigma_n, sigma_n below 1 kPa for a
    map in kPa or MPa, cells below -sigma_n, masked cells), each once, as UserWarnings."""
    for w in _liqcrit._plausibility(r["values"], np.ascontiguousarray(sigma, dtype=float),
                                    [int(k) for k in r["frame_index"]], r.get("units", ""),
                                    float(r.get("unit_factor", 1.0)),
                                    r.get("where") or r.get("variable", "values")):
        warnings.warn(w, stacklevel=stacklevel)


def _run(r, sigma_n, criteria, slope, tolerance, decide, mask, max_angle, slope_y):
    if isinstance(criteria, (list, tuple)):
        criteria = ",".join(criteria)
    return _liqcrit._analyze(
        r["values"], np.ascontiguousarray(r["z"], dtype=float),
        None if r["y"] is None else np.ascontiguousarray(r["y"], dtype=float),
        np.ascontiguousarray(r["x"], dtype=float), bool(r["periodic_x"]), bool(r["periodic_y"]),
        _sigma(r, sigma_n), DEFAULT_TOLERANCE if tolerance is None else float(tolerance),
        criteria or "", int(slope), slope_y, max_angle, mask, bool(decide))


class _CheckedCoarseGrain(str):
    """A coarse_grain= value already checked against its source (the dask blocks lose it)."""


def _coarse_grain(obj, coarse_grain):
    """(text, attributes) of coarse_grain=, as analyze --coarse-grain: `model` is checked
    against the run file obj comes from (a path, or a DataArray/Dataset opened from one)."""
    text = "none" if coarse_grain is None else str(coarse_grain)
    path = None
    if isinstance(obj, (str, os.PathLike)):
        path = os.fspath(obj)
    elif hasattr(obj, "encoding") and obj.encoding.get("source"):
        path = str(obj.encoding["source"])
    # A value checked before the dask blocks is only parsed again (the blocks lose the source).
    info = _liqcrit._coarse_grain_check(text, path,
                                        not isinstance(coarse_grain, _CheckedCoarseGrain))
    attrs = {"coarse_grain": info["method"],
             "coarse_grain_description": info["description"]}
    if info["length"] is not None:
        attrs["coarse_grain_length"] = float(info["length"])
    return _CheckedCoarseGrain(text), attrs


def analyze(obj, sigma_n=None, criteria=None, slope=1, periodic=None, tolerance=None,
            units=None, *, spacing=None, dims=None, variable=None, frames=None, decide=False,
            mask="impassable", max_angle=None, slope_y=None, coarse_grain=None):
    """Every criterion's record for every frame, as an ``xarray.Dataset``.

    obj: a path (netCDF, HDF5 or CSV, read as ``liqcrit analyze`` reads it), an
    ``xarray.DataArray`` (or a Dataset with one pressure variable) whose dimensions are named
    time/z/y/x (or aliases, CF ``axis`` attributes, or ``dims=``), or a numpy array holding one
    frame (z, x) or (z, y, x) with ``spacing`` = cell sizes in m. A chunked (dask) DataArray
    gives a lazy Dataset computed chunk by chunk of frames (``.compute()`` runs it, on any Dask
    scheduler).

    sigma_n: Pa (a number, one per frame, or text such as "2.4 MPa"); default: the input's.
    criteria: comma list or list of names, or "all"; default: p_mean, p_max, planar, surface,
    percolation. tolerance: relative; default DEFAULT_TOLERANCE (docs/physics.md 3.5).
    units: the pressure units, overriding the input's (a DataArray without units is read as
    Pa with a warning). periodic: the layer wraps around in x (and y); default: the input's
    ``periodic`` attribute (a DataArray's, else its Dataset's or file's), else not periodic.
    Implausible inputs (the layer mean above 3 sigma_n, sigma_n below 1 kPa for a map in kPa or
    MPa, cells below -sigma_n, masked cells) give one UserWarning each.

    The Dataset has the variables and attributes of ``liqcrit analyze --out``: ``sigma_n``,
    ``time`` and ``frame_index`` over ``frame``, and for each criterion NAME
    ``NAME_best_average``, ``NAME_margin``, ``NAME_effective_stress``, ``NAME_liquefied`` and
    its geometry ``NAME_FIELD``.

    coarse_grain: "none" (default), "model" or a LENGTH (m, or text such as "4 mm"), as
    ``analyze --coarse-grain``: the maps are filtered in z before the criteria read them
    (docs/physics.md section 3.7); "model" needs a liqcrit simulate run (a path, or a DataArray
    opened from one). The Dataset states it in the attributes ``coarse_grain``,
    ``coarse_grain_length`` (a length only) and ``coarse_grain_description``.
    """
    import xarray as xr
    cg, cg_attrs = _coarse_grain(obj, coarse_grain)
    if isinstance(obj, xr.DataArray) and obj.chunks is not None and frames is None:
        return _analyze_dask(obj, sigma_n=sigma_n, criteria=criteria, slope=slope,
                             periodic=periodic, tolerance=tolerance, units=units, dims=dims,
                             decide=decide, mask=mask, max_angle=max_angle, slope_y=slope_y,
                             coarse_grain=cg)
    r = _frames(obj, spacing=spacing, dims=dims, variable=variable, units=units,
                periodic=periodic, frames=frames)
    raw = r["values"]
    if cg != "none":  # the criteria read the filtered maps; the warnings the stored ones
        r["values"] = _liqcrit._coarse_grain_apply(np.ascontiguousarray(raw, dtype=float),
                                                   np.ascontiguousarray(r["z"], dtype=float),
                                                   str(cg))
    out = _run(r, sigma_n, criteria, slope, tolerance, decide, mask, max_angle, slope_y)
    r["values"] = raw
    _warn_plausibility(r, _sigma(r, sigma_n))
    ds = _dataset(r, out, _sigma(r, sigma_n),
                  DEFAULT_TOLERANCE if tolerance is None else float(tolerance))
    ds.attrs.update(cg_attrs)
    return ds


def _dataset(r, out, sigma, tolerance):
    import xarray as xr
    nt = r["values"].shape[0]
    coords = {
        "z": ("z", np.asarray(r["z"], dtype=float),
              {"units": "m", "long_name": "height above the bottom boundary", "axis": "Z",
               "positive": "up"}),
        "x": ("x", np.asarray(r["x"], dtype=float),
              {"units": "m", "long_name": "position along the layer (x)", "axis": "X"}),
    }
    if out["rank"] == 3:
        coords["y"] = ("y", np.asarray(r["y"], dtype=float),
                       {"units": "m", "long_name": "position along the layer (y)", "axis": "Y"})
    times = np.asarray(r["times"], dtype=float) if r["has_time"] else np.full(nt, np.nan)
    coords["time"] = ("frame", times, {"units": "s", "long_name": "time of the frame",
                                       "axis": "T"})
    data = {
        "frame_index": ("frame", np.asarray(r["frame_index"], dtype=np.int32),
                        {"long_name": "frame index in the input"}),
        "sigma_n": ("frame", sigma, {"units": "Pa", "long_name": "applied normal stress"}),
    }
    sizes = {"interval": (len(r["z"]) + 1) // 2, "bound": 2}
    for v in out["variables"]:
        rec = out["records"][v["criterion"]]
        a = rec["fields"][v["part"]] if v["is_field"] else rec[v["part"]]
        a = np.asarray(a)
        if v["type"] != "float64":
            a = a.astype(float)  # missing stays NaN (the file stores -1 as _FillValue)
        attrs = {}
        if v["units"]:
            attrs["units"] = v["units"]
        attrs["long_name"] = v["long_name"]
        for k, val in v["attributes"].items():
            if k != "coordinates":
                attrs[k] = val
        if v["flag_values"]:
            attrs["flag_values"] = np.asarray(v["flag_values"], dtype=np.int8)
        dims = list(v["dims"])
        data[v["name"]] = (dims, a.reshape([nt if d == "frame" else
                                            sizes.get(d, a.shape[dims.index(d)])
                                            for d in dims]), attrs)
    ds = xr.Dataset(data, coords=coords)
    ds.attrs.update({
        "Conventions": "CF-1.8",
        "liqcrit_schema": "results",
        "liqcrit_schema_version": _liqcrit.results_schema_version,
        "title": "liqcrit analyze results",
        "tolerance": tolerance,
        "source_file": r.get("path", ""),
        "source_variable": r.get("variable", ""),
    })
    return ds


def _analyze_dask(da, **kw):
    """A lazy Dataset over the frames of a chunked DataArray: xarray.map_blocks calls the
    criteria once per chunk of frames, on whatever Dask scheduler is active."""
    import xarray as xr
    _require_real(da.dtype, f"DataArray '{da.name if da.name is not None else 'values'}'")
    tdim = da.dims[0]
    role = (kw["dims"][0].lower() if kw["dims"] is not None else
            _role(tdim, da.coords[tdim] if tdim in da.coords else None))
    if role not in ("time", "t", "frame"):
        raise ValueError("dask: the DataArray's first dimension must be its frames (time), and "
                         "only it may be chunked")
    if kw["periodic"] is None:  # resolved once, as the serial call does (the blocks lose it)
        kw["periodic"] = _periodic_from_attrs(da.attrs)
        if kw["periodic"] is None:
            source = _source_metadata(da)
            kw["periodic"] = bool(source["periodic_x"]) if source is not None else False
    if any(len(c) > 1 for c in da.chunks[1:]):
        da = da.chunk({d: -1 for d in da.dims[1:]})  # every frame is analysed whole

    def block(chunk):
        # The frame times come back from the input below; the blocks carry only the records.
        ds = analyze(chunk, **kw).drop_vars("time")
        return ds.rename_dims({"frame": tdim}) if tdim != "frame" else ds

    plain = da.drop_vars([c for c in da.coords if tdim in da[c].dims])
    sample = block(plain.isel({tdim: slice(0, 1)}).compute())
    template = sample.isel({tdim: np.zeros(da.sizes[tdim], dtype=int)})
    template = template.chunk({tdim: da.chunks[0]})
    out = xr.map_blocks(block, plain, template=template)
    if tdim != "frame":
        out = out.rename_dims({tdim: "frame"})
    times = np.full(da.sizes[tdim], np.nan)
    if tdim in da.coords:
        t = da[tdim].values
        if np.issubdtype(t.dtype, np.datetime64):
            t = (t - t[0]) / np.timedelta64(1, "s")
        times = np.asarray(t, dtype=float)
    out = out.assign_coords(time=("frame", times, {"units": "s", "long_name": "time of the frame",
                                                   "axis": "T"}))
    out["frame_index"] = ("frame", np.arange(da.sizes[tdim], dtype=np.int32),
                          {"long_name": "frame index in the input"})
    return out


_SPECS = {}


def _specs(name, rank):
    key = (name, rank)
    if key not in _SPECS:
        _SPECS[key] = _liqcrit._field_specs(name, rank)
    return _SPECS[key]


_AXES = {}
def _axes(shape, spacing):
    key = (shape, spacing)
    axes = _AXES.get(key)
    if axes is None:
        if len(spacing) != len(shape):
            raise ValueError(f"spacing: expected {len(shape)} cell sizes, got {len(spacing)}")
        axes = tuple((np.arange(n) + 0.5) * float(d) for n, d in zip(shape, spacing))
        if len(_AXES) > 64:
            _AXES.clear()
        _AXES[key] = axes
    return axes


def _single(name, obj, sigma_n, spacing, frame, slope, tolerance, periodic, units, dims,
            variable, decide, mask, max_angle, slope_y):
    tol = DEFAULT_TOLERANCE if tolerance is None else float(tolerance)
    if type(obj) is np.ndarray and obj.ndim in (2, 3) and frame is None:
        # The fast path: one frame, one criterion, the C++ workspace kept between calls.
        if spacing is None:
            raise ValueError("spacing: give the cell sizes in m, (dz, dx) or (dz, dy, dx), for "
                             "a numpy array")
        if sigma_n is None:
            raise ValueError("values: no sigma_n for a numpy array; give sigma_n=")
        _require_real(obj.dtype, "values")
        axes = _axes(obj.shape, tuple(np.atleast_1d(spacing).tolist()))
        factor = 1.0 if units is None else _liqcrit._pressure_factor(units)
        values = obj if units is None else obj * factor
        p = False if periodic is None else bool(periodic)  # bounded unless said (docs/io.md)
        s = _liqcrit._parse_pressure(sigma_n) if isinstance(sigma_n, str) else float(sigma_n)
        rec = _liqcrit._record(values, axes[0], axes[1] if obj.ndim == 3 else None, axes[-1],
                               p, p, s, tol, name, int(slope), slope_y, max_angle, mask,
                               bool(decide))
        _warn_plausibility(dict(values=values[np.newaxis], frame_index=[0], where="values",
                                units=str(units or ""), unit_factor=factor), [s],
                           stacklevel=4)
        return rec
    r = _frames(obj, spacing=spacing, dims=dims, variable=variable, units=units,
                periodic=periodic, frames=0 if frame is None else frame)
    if r["values"].shape[0] != 1:
        raise ValueError("frame: choose one frame")
    s = _sigma(r, sigma_n)[0]
    rec = _liqcrit._record(r["values"][0], r["z"], r["y"], r["x"], bool(r["periodic_x"]),
                           bool(r["periodic_y"]), float(s), tol, name, int(slope), slope_y,
                           max_angle, mask, bool(decide))
    _warn_plausibility(r, [s], stacklevel=4)
    return rec


def planar(obj, sigma_n=None, *, spacing=None, frame=None, tolerance=None, periodic=None,
           units=None, dims=None, variable=None):
    """The best horizontal plane of one frame (``frame=`` picks it in a series): a dict with
    best_average, margin, effective_stress, liquefied, best_row, best_z, profile (per row, Pa)
    and intervals (an (n, 2) array of z-intervals, m, where the profile reaches
    sigma_n (1 - tolerance)). obj, sigma_n and the keywords as for analyze()."""
    return _single("planar", obj, sigma_n, spacing, frame, 1, tolerance, periodic, units, dims,
                   variable, False, "impassable", None, None)


def surface(obj, sigma_n=None, *, spacing=None, frame=None, slope=1, tolerance=None,
            periodic=None, units=None, dims=None, variable=None, decide=False,
            mask="impassable", max_angle=None, slope_y=None):
    """The exact best separating surface of one frame within the slope bound (``slope=K`` rows
    per column; 3D by minimum cut): a dict with best_average, margin, effective_stress,
    liquefied, rows and z (per column, numpy arrays), slope, certificate, lower_bound,
    upper_bound, ... obj, sigma_n and the keywords as for analyze(). Repeated calls on frames
    of one grid reuse the search's workspace."""
    return _single("surface", obj, sigma_n, spacing, frame, slope, tolerance, periodic, units,
                   dims, variable, decide, mask, max_angle, slope_y)


def open_run(path):
    """A run file of ``liqcrit simulate`` as an ``xarray.Dataset`` (time series over ``time``,
    pressure maps ``pore_pressure(frame, z, x)``). Refuses files of another liqcrit schema."""
    import xarray as xr
    ds = xr.open_dataset(os.fspath(path))
    schema = ds.attrs.get("liqcrit_schema")
    if schema is not None and schema != "run":
        ds.close()
        raise ValueError(f"{path}: a liqcrit {schema} file, not a run file")
    if ds.attrs.get("liqcrit_complete", "yes") == "no":
        warnings.warn(f"{path}: the file is not marked complete (still being written, or its "
                      "writer stopped early)", stacklevel=2)
    return ds


def _executable():
    exe = os.environ.get("LIQCRIT_EXE")
    if exe:
        return exe
    here = os.path.dirname(os.path.abspath(__file__))
    # The build tree (<build>/python/liqcrit -> <build>/apps/liqcrit), then an installed
    # prefix (<prefix>/lib/python3.N/dist-packages/liqcrit -> <prefix>/bin/liqcrit).
    for candidate in (os.path.join(here, "..", "..", "apps", "liqcrit"),
                      os.path.join(here, "..", "..", "..", "..", "bin", "liqcrit")):
        if os.path.isfile(candidate) and os.access(candidate, os.X_OK):
            return os.path.normpath(candidate)
    return "liqcrit"


def simulate(scene, overrides=None, out=None, *, quiet=True):
    """Runs a scene of the reference simulator (``liqcrit simulate SCENE --set K=V ... --out
    OUT``). overrides: a dict {"section.key": value} or a list of "section.key=value". Returns
    the run as open_run(out) when out is given, else None. Scene problems raise ValueError with
    the simulator's one-line message."""
    args = [_executable(), "simulate", os.fspath(scene)]
    if isinstance(overrides, dict):
        overrides = [f"{k}={v}" for k, v in overrides.items()]
    for o in overrides or []:
        args += ["--set", str(o)]
    if out is not None:
        args += ["--out", os.fspath(out)]
    if quiet:
        args.append("-q")
    p = subprocess.run(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if p.returncode != 0:
        lines = [line for line in p.stderr.splitlines() if line.startswith("liqcrit")]
        msg = lines[-1] if lines else p.stderr.strip()
        raise ValueError(msg.removeprefix("liqcrit: "))
    return open_run(out) if out is not None else None


def validate(runs, *, mu_threshold=0.01, window=1e-3, block=0.05, tolerance=None,
             inertial_ratio=10.0, boot=1000, null="time-shift", null_draws=200,
             shuffle_draws=20, seed=1, roc=False, sensitivity=False, inertia_threshold=0.1,
             criteria_from_maps=None):
    """The in-run criteria of simulator runs scored against their friction drops, as
    ``liqcrit validate`` scores them (the same C++ library), as an ``xarray.Dataset``.

    runs: a run file path or a list of them. The Dataset has the variables of
    ``liqcrit validate --out`` over ``criterion`` (recall, precision, lift, ... with their 95%
    intervals) and ``event`` (onset, duration, the criteria that explain it), and the layer's
    statements as attributes.

    inertia_threshold (``--inertia-threshold``): an event is inertial when the upper block's
    momentum rate across its onset, over sigma_n L (``event_block_inertia``), reaches it; runs
    without the ``upper_momentum_x`` series fall back on ``inertial_ratio`` (kinetic energy).
    ``recall_inertial`` and ``recall_quasi_static`` split each criterion's recall by that flag.

    criteria_from_maps (``--criteria-from-maps``): ``"none"``, ``"model"`` or a LENGTH (in m,
    or a string with a unit, ``"4 mm"``): every run's criteria computed from its pressure
    frames at that scale, in place of its in-run series (the attribute ``coarse_grain`` states
    the scale); None: the in-run series.

    roc=True (``validate --roc``): the equal-alarm-rate comparison, as in ``--out``:
    ``roc_level`` over ``level`` (the threshold as a fraction of sigma_n), ``roc_recall`` and
    ``roc_base_rate`` over (``criterion``, ``level``), ``roc_partial_area`` over ``criterion``,
    and the matched comparison as attributes ``roc_surface_recall``,
    ``roc_surface_base_rate``, ``roc_plane_recall_at_surface_base_rate``,
    ``roc_surface_minus_plane`` (with ``_lo``, ``_hi``: its 95% interval) and
    ``roc_max_base_rate``.

    sensitivity=True (``validate --sensitivity``): the headline scores with one option changed
    at a time, over a ``sensitivity`` dimension: ``sensitivity_option`` (window,
    mu_threshold, tolerance, decluster), ``sensitivity_value``, ``sensitivity_events`` and
    ``sensitivity_{planar,surface}_{recall,base_rate,lift}`` (point values; the names of
    ``--json``'s ``sensitivity`` array).
    """
    import xarray as xr
    if isinstance(runs, (str, os.PathLike)):
        runs = [runs]
    r = _liqcrit._validate([os.fspath(p) for p in runs], float(mu_threshold), float(window),
                           float(block),
                           DEFAULT_TOLERANCE if tolerance is None else float(tolerance),
                           float(inertial_ratio), int(boot), int(null_draws), int(shuffle_draws),
                           str(null), int(seed), bool(roc), bool(sensitivity),
                           float(inertia_threshold),
                           "" if criteria_from_maps is None else str(criteria_from_maps))
    data = {}
    for dim, key in (("criterion", "criterion_columns"), ("event", "event_columns")):
        for c in r[key]:
            attrs = {"long_name": c["long_name"]}
            if c["units"]:
                attrs["units"] = c["units"]
            data[c["name"]] = (dim, np.asarray(c["values"], dtype=float), attrs)
    if "roc" in r:
        data.update(_roc_variables(r["roc"]))
    if "sensitivity" in r:
        data.update(_sensitivity_variables(r["sensitivity"]))
    ds = xr.Dataset(data, coords={"criterion": ("criterion", list(r["criteria"]))})
    ds.attrs.update({
        "liqcrit_schema": "validation", "runs": " ".join(r["runs"]), "seconds": r["seconds"],
        "mu_threshold": float(mu_threshold), "window": float(window), "null": str(null),
        "events_per_second": r["events_per_second"][0],
        "events_per_second_interval": list(r["events_per_second"][1:]),
        "share_max_p_above_sigma_n": r["share_max_p_above_sigma_n"][0],
        "share_max_p_above_sigma_n_interval": list(r["share_max_p_above_sigma_n"][1:]),
        "largest_mean_p_over_sigma_n": r["largest_mean_p_over_sigma_n"],
        "share_mean_p_above_sigma_n": r["share_mean_p_above_sigma_n"],
        "inertial_events": int(r["inertial_events"]),
        "criterion_interval": r["criterion_interval"],
        "runs_criteria_from_maps": r["runs_criteria_from_maps"],
        "coarse_grain": r["coarse_grain"]["method"],
        "coarse_grain_description": r["coarse_grain"]["description"],
    })
    if r["coarse_grain"]["length"] is not None:
        ds.attrs["coarse_grain_length"] = float(r["coarse_grain"]["length"])
    if "roc" in r:
        roc_r = r["roc"]
        diff = roc_r["surface_minus_plane"]
        ds.attrs.update({
            "roc_surface_recall": roc_r["surface_recall"],
            "roc_surface_base_rate": roc_r["surface_base_rate"],
            "roc_plane_recall_at_surface_base_rate": roc_r["plane_recall_at_surface_base_rate"],
            "roc_surface_minus_plane": diff[0], "roc_surface_minus_plane_lo": diff[1],
            "roc_surface_minus_plane_hi": diff[2],
            "roc_max_base_rate": roc_r["max_base_rate"],
        })
    return ds


def _roc_variables(roc):
    """validate --roc's curves as the variables of validate --out (report.cpp defineRoc)."""
    curves = roc["curves"]
    return {
        "roc_level": ("level", np.asarray(roc["levels"], dtype=float),
                      {"units": "1",
                       "long_name": "alarm level: peak >= level sigma_n (within round-off)"}),
        "roc_recall": (("criterion", "level"),
                       np.asarray([c["recall"] for c in curves], dtype=float),
                       {"units": "1", "long_name": "recall"}),
        "roc_base_rate": (("criterion", "level"),
                          np.asarray([c["base_rate"] for c in curves], dtype=float),
                          {"units": "1", "long_name": "share of time in an alarm window"}),
        "roc_partial_area": ("criterion", np.asarray([c["partial_area"] for c in curves],
                                                     dtype=float),
                             {"units": "1", "long_name": "area under recall against base rate, "
                                                         "base rate 0 to max_base_rate"}),
    }


def _sensitivity_variables(rows):
    """validate --sensitivity's rows over a ``sensitivity`` dimension (--json's names)."""
    dim = "sensitivity"
    data = {
        "sensitivity_option": (dim, np.asarray([s["option"] for s in rows], dtype=object),
                               {"long_name": "the option changed (the others as given)"}),
        "sensitivity_value": (dim, np.asarray([s["value"] for s in rows], dtype=float),
                              {"long_name": "its value (s for window and decluster, else 1)"}),
        "sensitivity_events": (dim, np.asarray([s["events"] for s in rows], dtype=float),
                               {"units": "1", "long_name": "events"}),
    }
    names = {"recall": "recall", "base_rate": "share of time in an alarm window",
             "lift": "recall / base rate"}
    for crit in ("planar", "surface"):
        for key, long_name in names.items():
            data[f"sensitivity_{crit}_{key}"] = (
                dim, np.asarray([s[crit][key] for s in rows], dtype=float),
                {"units": "1", "long_name": f"{crit}: {long_name}"})
    return data
