"""The rerun backend of :class:`seadeploy.record.base.Recorder` (the only module importing rerun).

Entity layout
-------------
Paths are checked by :func:`seadeploy.record.base.check_path` (lowercase
``[a-z0-9_]`` parts) and stored in the ``.rrd`` with a leading ``/``:

- ``world/...`` is the 3-D scene in the local ENU frame, metres (x east,
  y north, z up; the sea surface is z = 0). ``world`` itself carries the
  static view coordinates (right-handed, z up). Conventional children:
  ``world/seabed`` (static mesh), ``world/platform``, ``world/path``,
  ``world/capsules``, ``world/meshes/...``, ``world/sensors``, ``world/arrays``.
- ``plots/<group>/<series>`` are time series, e.g. ``plots/energy/used_j``,
  ``plots/pressures/chamber_0_pa``; a unit suffix on the leaf is encouraged.

There is one timeline, ``sim_time`` (a duration, simulation seconds); the
default ``log_time`` timeline is switched off. Static data (``static=True``)
has no time. ``series`` goes through ``send_columns`` with its own times and
ignores :meth:`RecorderRerun.set_time`.

Default blueprint
-----------------
Sent at :meth:`RecorderRerun.close` into the same ``.rrd``: a 3-D view of
``/world`` on the left; on the right, one tab with a time-series view per
``plots/<group>`` seen during the run (series directly under ``plots/`` share
a ``plots`` tab), and a text-log view under it if any text was logged.

Writing
-------
Data streams to a hidden temp file beside the target (``.NAME.rrd.HOST.PID.XXXX.part``,
:func:`seadeploy.io.temp_file_beside`) and is renamed onto the target by
:meth:`RecorderRerun.close`, so the ``.rrd`` exists whole or not at all.
:meth:`RecorderRerun.abort` (or leaving a ``with`` block by an exception, or dropping an
unclosed recorder) removes the temp file; one left by a killed process goes at the next
recording to the same target.

Replay
------
``rerun run.rrd`` (the viewer ships with ``rerun-sdk``). :func:`read_rrd` and
:func:`read_rrd_info` read a recording back (for tests) with
``rerun.chunk.RrdReader``.
"""

from __future__ import annotations

import math
import os
import uuid
import weakref
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pyarrow as pa
import rerun as rr
import rerun.blueprint as rrb
from rerun.chunk import RrdReader

from seadeploy.io import default_file_mode, temp_file_beside
from seadeploy.record.base import PLOTS, WORLD, check_path

__all__ = ["RecorderRerun", "RrdEntity", "RrdInfo", "read_rrd", "read_rrd_info",
           "APPLICATION_ID", "TIMELINE"]

APPLICATION_ID = "seadeploy"
TIMELINE = "sim_time"
_PLOTS_ROOT_TAB = "plots"


def _discard(stream: rr.RecordingStream, tmp: str) -> None:
    """Disconnect ``stream`` and remove its temp file (abort and finalizer path)."""
    try:
        stream.disconnect()
    finally:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass


class RecorderRerun:
    """Write a ``.rrd`` recording; implements :class:`seadeploy.record.base.Recorder`.

    Parameters
    ----------
    path
        Target file; must end in ``.rrd`` and its directory must exist. It is
        created (or replaced) only by :meth:`close`.
    recording_name
        Name shown in the viewer; defaults to the file's stem.

    Use as a context manager: a clean exit closes, an exception aborts.
    """

    def __init__(self, path: str | os.PathLike, *, recording_name: str | None = None) -> None:
        self.path = Path(path)
        if self.path.suffix != ".rrd":
            raise ValueError(f"recording path '{self.path}' must end in .rrd")
        directory = self.path.parent
        if not directory.is_dir():
            raise FileNotFoundError(f"directory '{directory}' of recording '{self.path}' does not exist")
        self.recording_name = recording_name if recording_name is not None else self.path.stem
        self.t_s = 0.0
        self._plot_paths: set[str] = set()
        self._has_text = False
        self._state = "open"

        stream = rr.RecordingStream(APPLICATION_ID, recording_id=uuid.uuid4())
        if not stream.is_enabled():
            raise RuntimeError("rerun logging is disabled (RERUN=off?); cannot write a recording")
        fd, tmp = temp_file_beside(self.path)
        os.close(fd)
        self._stream = stream
        self._tmp = tmp
        self._finalizer = weakref.finalize(self, _discard, stream, tmp)
        try:
            stream.set_log_time_enabled(False)
            stream.set_log_tick_enabled(False)
            stream.save(tmp)
            stream.send_recording_name(self.recording_name)
            stream.log(WORLD, rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
            stream.set_time(TIMELINE, duration=0.0)
        except BaseException:
            self.abort()
            raise

    # -- context manager -------------------------------------------------------------------
    def __enter__(self) -> RecorderRerun:
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        if exc_type is None:
            self.close()
        else:
            self.abort()

    # -- helpers ---------------------------------------------------------------------------
    @property
    def temp_path(self) -> Path:
        """The temp file being written (gone after :meth:`close` or :meth:`abort`)."""
        return Path(self._tmp)

    @property
    def closed(self) -> bool:
        """True once :meth:`close` or :meth:`abort` has run."""
        return self._state != "open"

    def _entity(self, path: str) -> str:
        if self._state != "open":
            raise RuntimeError(f"recorder for '{self.path}' is {self._state}")
        check_path(path)
        if path.split("/")[0] == PLOTS:
            self._plot_paths.add(path)
        return path

    # -- the Recorder protocol -------------------------------------------------------------
    def set_time(self, t_s: float) -> None:
        """Set ``sim_time`` (seconds) for the following non-static logs."""
        if self._state != "open":
            raise RuntimeError(f"recorder for '{self.path}' is {self._state}")
        t_s = float(t_s)
        if not math.isfinite(t_s):
            raise ValueError(f"sim_time must be finite, got {t_s}")
        self.t_s = t_s
        self._stream.set_time(TIMELINE, duration=t_s)

    def scalar(self, path: str, value: float) -> None:
        """One value of a time series at the current ``sim_time``."""
        self._stream.log(self._entity(path), rr.Scalars(float(value)))

    def series(self, path: str, times_s: np.ndarray, values: np.ndarray) -> None:
        """A whole series in one ``send_columns`` call; ``values`` is (n,) or (n, k)."""
        entity = self._entity(path)
        times = np.asarray(times_s, dtype=float)
        vals = np.asarray(values, dtype=float)
        if times.ndim != 1 or vals.ndim not in (1, 2) or len(vals) != len(times):
            raise ValueError(f"series '{path}': times {times.shape} and values {vals.shape} "
                             "must be (n,) and (n,) or (n, k)")
        if not np.all(np.isfinite(times)):
            raise ValueError(f"series '{path}': times must be finite")
        self._stream.send_columns(
            entity,
            indexes=[rr.TimeColumn(TIMELINE, duration=times)],
            columns=rr.Scalars.columns(scalars=vals),
        )

    def points(self, path: str, positions_m: np.ndarray, *, radii_m=None, colors=None,
               labels=None, static: bool = False) -> None:
        """3-D points (``Points3D``); positions (n, 3) metres."""
        entity = self._entity(path)
        pos = np.asarray(positions_m, dtype=float).reshape(-1, 3)
        self._stream.log(entity, rr.Points3D(pos, radii=radii_m, colors=colors, labels=labels),
                         static=static)

    def line_strips(self, path: str, strips_m: list[np.ndarray], *, colors=None,
                    radii_m=None, static: bool = False) -> None:
        """3-D polylines (``LineStrips3D``); each strip (k, 3) metres."""
        entity = self._entity(path)
        strips = [np.asarray(s, dtype=float).reshape(-1, 3) for s in strips_m]
        self._stream.log(entity, rr.LineStrips3D(strips, colors=colors, radii=radii_m),
                         static=static)

    def mesh(self, path: str, vertices_m: np.ndarray, triangles: np.ndarray, *,
             colors=None, static: bool = False) -> None:
        """A triangle mesh (``Mesh3D``); ``colors`` is one colour or one per vertex."""
        entity = self._entity(path)
        verts = np.asarray(vertices_m, dtype=float).reshape(-1, 3)
        tris = np.asarray(triangles)
        if tris.size and (not np.issubdtype(tris.dtype, np.integer) or tris.min() < 0
                          or tris.max() >= len(verts)):
            raise ValueError(f"mesh '{path}': triangles must be integer indices into "
                             f"{len(verts)} vertices")
        tris = tris.astype(np.uint32).reshape(-1, 3)
        kwargs = {}
        if colors is not None:
            c = np.asarray(colors)
            if c.ndim == 1:
                kwargs["albedo_factor"] = c
            else:
                kwargs["vertex_colors"] = c
        self._stream.log(entity, rr.Mesh3D(vertex_positions=verts, triangle_indices=tris, **kwargs),
                         static=static)

    def text(self, path: str, text: str, *, static: bool = False) -> None:
        """A text log entry (``TextLog``)."""
        entity = self._entity(path)
        self._has_text = True
        self._stream.log(entity, rr.TextLog(str(text)), static=static)

    # -- finishing -------------------------------------------------------------------------
    def blueprint(self) -> rrb.Blueprint:
        """The default layout for what has been logged so far (sent by :meth:`close`)."""
        groups: dict[str, list[str]] = {}
        for p in sorted(self._plot_paths):
            parts = p.split("/")
            if len(parts) >= 3:
                groups.setdefault(parts[1], [])
            else:  # "plots" or "plots/x": an ungrouped series
                groups.setdefault(_PLOTS_ROOT_TAB, []).append("/" + p)
        plot_views = []
        for name in sorted(groups):
            loose = groups[name]
            if loose:  # name == "plots": only the series directly under plots/
                plot_views.append(rrb.TimeSeriesView(origin=f"/{PLOTS}", contents=loose, name=name))
            else:
                plot_views.append(rrb.TimeSeriesView(origin=f"/{PLOTS}/{name}", name=name))
        right = []
        if plot_views:
            right.append(rrb.Tabs(*plot_views, active_tab=0))
        if self._has_text:
            right.append(rrb.TextLogView(origin="/", name="log"))
        world = rrb.Spatial3DView(origin=f"/{WORLD}", name=WORLD)
        if not right:
            return rrb.Blueprint(world)
        side = right[0] if len(right) == 1 else rrb.Vertical(*right, row_shares=[3, 1])
        return rrb.Blueprint(rrb.Horizontal(world, side, column_shares=[3, 2]))

    def close(self) -> None:
        """Send the blueprint, flush, finish the file and rename it onto the target.

        Idempotent; on failure the temp file is removed and the target left untouched."""
        if self._state != "open":
            return
        try:
            self._stream.send_blueprint(self.blueprint(), make_active=True, make_default=True)
            self._stream.flush()
            self._stream.disconnect()  # finalizes the file sink (footer written, file closed)
            os.chmod(self._tmp, default_file_mode())
            os.replace(self._tmp, self.path)
        except BaseException:
            self.abort()
            raise
        self._finalizer.detach()
        self._state = "closed"

    def abort(self) -> None:
        """Drop the recording: remove the temp file; the target is not touched.

        A no-op after :meth:`close` (the finished file is kept)."""
        if self._state == "closed":
            return
        self._state = "aborted"
        self._finalizer()  # runs _discard once, then is dead


# -- reading back ------------------------------------------------------------------------------
@dataclass(frozen=True)
class RrdEntity:
    """What one entity holds in a recording (as read by :func:`read_rrd`).

    ``scalar_times_s``/``scalar_values`` are the ``Scalars`` rows on ``sim_time``, sorted
    by time (values (n,) for one series, (n, k) for k); ``texts`` are ``(t_s | None, text)``
    with ``None`` for static rows."""

    path: str
    static: bool
    components: frozenset[str]
    times_s: np.ndarray
    scalar_times_s: np.ndarray
    scalar_values: np.ndarray
    texts: tuple[tuple[float | None, str], ...] = ()

    def scalar_at(self, t_s: float, *, atol: float = 1e-9) -> float | np.ndarray:
        """The scalar logged at ``sim_time`` ``t_s`` (KeyError if none)."""
        hit = np.flatnonzero(np.abs(self.scalar_times_s - t_s) <= atol)
        if hit.size == 0:
            raise KeyError(f"{self.path}: no scalar at sim_time {t_s}")
        v = self.scalar_values[hit[-1]]
        return float(v) if np.ndim(v) == 0 else v


@dataclass(frozen=True)
class RrdInfo:
    """Store-level facts of a ``.rrd`` (as read by :func:`read_rrd_info`).

    ``views`` are ``(class_identifier, space_origin)`` of the blueprint's views, e.g.
    ``("3D", "/world")`` or ``("TimeSeries", "/plots/energy")``."""

    application_id: str
    recording_id: str
    recording_name: str | None
    timelines: frozenset[str]
    has_blueprint: bool
    views: tuple[tuple[str, str], ...] = field(default=())


def _durations_s(column: pa.Array) -> np.ndarray:
    """A duration[ns] (or int) index column as float seconds."""
    ns = column.cast(pa.int64()).to_numpy(zero_copy_only=False)
    return ns.astype(float) / 1e9


def read_rrd(path: str | os.PathLike) -> dict[str, RrdEntity]:
    """Entities of the first recording in ``path``, keyed by rerun path (``"/world/seabed"``).

    Rerun-internal entities (``/__properties`` ...) are left out; see :func:`read_rrd_info`."""
    acc: dict[str, dict] = {}
    for chunk in RrdReader(path).stream():
        ep = chunk.entity_path
        if ep.startswith("/__"):
            continue
        a = acc.setdefault(ep, {"static": False, "components": set(), "times": [],
                                "st": [], "sv": [], "texts": []})
        batch = chunk.to_record_batch()
        names = set(batch.schema.names)
        comps = {n for n in names if n not in chunk.timeline_names and not n.startswith("rerun.")}
        a["components"] |= comps
        if chunk.is_static:
            a["static"] = True
            times = [None] * batch.num_rows
        elif TIMELINE in names:
            times = [float(x) for x in _durations_s(batch.column(TIMELINE))]
            a["times"].extend(times)
        else:
            continue
        if "Scalars:scalars" in names:
            for t, row in zip(times, batch.column("Scalars:scalars").to_pylist()):
                if t is not None and row is not None:
                    a["st"].append(t)
                    a["sv"].append(row)
        if "TextLog:text" in names:
            for t, row in zip(times, batch.column("TextLog:text").to_pylist()):
                for s in row or ():
                    a["texts"].append((t, s))
    out = {}
    for ep, a in sorted(acc.items()):
        order = np.argsort(np.asarray(a["st"], float), kind="stable")
        sv = np.asarray(a["sv"], float)
        sv = (sv.reshape(len(order), -1) if sv.size else sv.reshape(0, 1))[order]
        if sv.shape[1] == 1:
            sv = sv[:, 0]
        out[ep] = RrdEntity(
            path=ep, static=a["static"], components=frozenset(a["components"]),
            times_s=np.unique(np.asarray(a["times"], float)),
            scalar_times_s=np.asarray(a["st"], float)[order], scalar_values=sv,
            texts=tuple(sorted(a["texts"], key=lambda x: (x[0] is not None, x[0] or 0.0))),
        )
    return out


def read_rrd_info(path: str | os.PathLike) -> RrdInfo:
    """Application and recording ids, recording name, timelines and blueprint views of ``path``."""
    reader = RrdReader(path)
    recordings = reader.recordings()
    if not recordings:
        raise ValueError(f"'{path}' holds no recording")
    rec = recordings[0]
    name = None
    timelines: set[str] = set()
    for chunk in reader.stream(store=rec):
        timelines |= set(chunk.timeline_names)
        if chunk.entity_path == "/__properties":
            batch = chunk.to_record_batch()
            if "RecordingInfo:name" in batch.schema.names:
                for row in batch.column("RecordingInfo:name").to_pylist():
                    if row:
                        name = row[-1]
    views = []
    blueprints = reader.blueprints()
    for bp in blueprints:
        for chunk in reader.stream(store=bp):
            batch = chunk.to_record_batch()
            names = batch.schema.names
            if "ViewBlueprint:class_identifier" not in names:
                continue
            cls = batch.column("ViewBlueprint:class_identifier").to_pylist()
            origin = (batch.column("ViewBlueprint:space_origin").to_pylist()
                      if "ViewBlueprint:space_origin" in names else [None] * len(cls))
            for c, o in zip(cls, origin):
                if c:
                    views.append((c[-1], o[-1] if o else "/"))
    return RrdInfo(application_id=rec.application_id, recording_id=rec.recording_id,
                   recording_name=name, timelines=frozenset(timelines),
                   has_blueprint=bool(blueprints), views=tuple(sorted(views)))
