"""Reading run files back: an MCAP trajectory written by cleft into numpy arrays.

The file layout is documented in docs/file-formats.md and defined in crates/record
(``layout.rs``, ``mcap_recorder.rs``, ``json.rs``). This reader uses only the exact-number
channels; the ``/hull`` Foxglove scene is for viewing and is skipped:

* ``/topology`` (``cleft.Topology``, encoding ``cleft-binary``, one message): little-endian,
  magic ``CLTP``, u32 version (1), u32 n_nodes, u32 n_triangles, u32 n_bars, u32 reserved, then
  u32 × 3·n_triangles, u32 × 2·n_bars.
* ``/frame`` (``cleft.Frame``, ``cleft-binary``, one per recorded instant): magic ``CLFR``, u32
  version (1), u64 step, f64 time, u32 n_pos, u32 n_stress, u32 n_bar_force, u32 n_state (40-byte
  header), then f64 × 3·n_pos positions, f64 × 3·n_stress (σ11, σ22, σ12 in each triangle's
  local frame), f64 × n_bar_force bar forces, u8 × n_state wrinkle states (0 taut, 1 wrinkled,
  2 slack).
* ``/energies`` and ``/metrics`` (JSON objects with ``time``, ``step`` and numbers; ``null``
  stands for a non-finite value and is read as NaN).
* Metadata records ``cleft.run`` (written at start) and ``cleft.summary`` (written at finish,
  with ``complete = "true" | "false"`` and the counts).

The arrays are decoded with :func:`numpy.frombuffer` (no per-value Python work), so reading a
full-size run costs about the time to decompress it.
"""

from __future__ import annotations

import json
import math
import struct
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Dict, List, Optional, Union

import numpy as np
from numpy.typing import NDArray

from .errors import InputError

__all__ = ["Run", "read_run", "decode_frame", "decode_topology", "STATE_NAMES"]

#: Wrinkle-state codes of ``Run.states`` (``-1``: not recorded in that frame).
STATE_NAMES = {0: "taut", 1: "wrinkled", 2: "slack"}

LAYOUT_VERSION = 1
_FRAME_HEADER = struct.Struct("<4sIQdIIII")  # 40 bytes
_TOPO_HEADER = struct.Struct("<4sIIIII")  # 24 bytes
assert _FRAME_HEADER.size == 40 and _TOPO_HEADER.size == 24


@dataclass
class Run:
    """A run read back from its MCAP file (see :func:`read_run`).

    Frame arrays have the frame index first: ``times`` (F,), ``steps`` (F,), ``positions``
    (F, N, 3) in m, ``stresses`` (F, E, 3) as (σ11, σ22, σ12) in Pa in each triangle's local
    frame, in the solver's stress measure (docs/file-formats.md; the core resolves the Cauchy
    stress in each triangle's meridional/hoop frame, so σ11 is meridional and σ22 hoop),
    ``states`` (F, E) int8 (:data:`STATE_NAMES`), ``bar_forces`` (F, B) in N. A field a
    frame did not record is NaN (``states``: −1); a field no frame recorded has size 0 in its
    second dimension. ``triangles`` (E, 3) and ``bars`` (B, 2) are zero-based node indices.
    ``energies`` and ``metrics`` map series names (``time``, ``step``, ``kinetic``, …) to 1-D
    arrays. ``summary`` and ``run_info`` are the ``cleft.summary`` / ``cleft.run`` metadata;
    ``complete`` is False for an interrupted run or a file without a summary (a ``.partial``).
    """

    path: str
    times: NDArray[np.float64]
    steps: NDArray[np.int64]
    positions: NDArray[np.float64]
    stresses: NDArray[np.float64]
    states: NDArray[np.int8]
    bar_forces: NDArray[np.float64]
    triangles: NDArray[np.int64]
    bars: NDArray[np.int64]
    n_nodes: int
    energies: Dict[str, NDArray[Any]] = field(default_factory=dict)
    metrics: Dict[str, NDArray[Any]] = field(default_factory=dict)
    summary: Dict[str, str] = field(default_factory=dict)
    run_info: Dict[str, str] = field(default_factory=dict)
    complete: bool = False

    @property
    def n_frames(self) -> int:
        return len(self.times)

    def frame(self, i: int) -> Dict[str, Any]:
        """Frame ``i`` (negative counts from the end) as a dict of arrays."""
        return {
            "time": float(self.times[i]),
            "step": int(self.steps[i]),
            "positions": self.positions[i],
            "stresses": self.stresses[i],
            "states": self.states[i],
            "bar_forces": self.bar_forces[i],
        }

    def principal_stresses(self) -> NDArray[np.float64]:
        """Principal stresses ``(σ1 ≥ σ2)`` of every triangle and frame, shape (F, E, 2), Pa:
        ``σ1,2 = (σ11 + σ22)/2 ± √(((σ11 − σ22)/2)² + σ12²)`` (frame-independent)."""
        s = self.stresses
        m = 0.5 * (s[..., 0] + s[..., 1])
        r = np.sqrt((0.5 * (s[..., 0] - s[..., 1])) ** 2 + s[..., 2] ** 2)
        return np.stack([m + r, m - r], axis=-1)

    def __repr__(self) -> str:
        return (
            f"Run({self.path!r}, frames={self.n_frames}, nodes={self.n_nodes}, "
            f"triangles={len(self.triangles)}, bars={len(self.bars)}, complete={self.complete})"
        )


def decode_topology(data: bytes, *, path: Optional[str] = None) -> Dict[str, Any]:
    """Decode one ``cleft.Topology`` message: ``n_nodes``, ``triangles`` (E, 3), ``bars`` (B, 2)."""
    where = "/topology"
    if len(data) < _TOPO_HEADER.size:
        raise InputError(f"message has {len(data)} bytes, the header needs 24", path=path, field=where)
    magic, version, n_nodes, nt, nb, _ = _TOPO_HEADER.unpack_from(data)
    if magic != b"CLTP" or version != LAYOUT_VERSION:
        raise InputError(
            f"magic {magic!r} version {version}; this reader knows b'CLTP' version {LAYOUT_VERSION}",
            path=path,
            field=where,
        )
    need = _TOPO_HEADER.size + 4 * (3 * nt + 2 * nb)
    if len(data) != need:
        raise InputError(f"message has {len(data)} bytes, the header says {need}", path=path, field=where)
    ints = np.frombuffer(data, dtype="<u4", offset=_TOPO_HEADER.size)
    tris = ints[: 3 * nt].reshape(nt, 3).astype(np.int64)
    bars = ints[3 * nt :].reshape(nb, 2).astype(np.int64)
    return {"n_nodes": int(n_nodes), "triangles": tris, "bars": bars}


def decode_frame(data: bytes, *, path: Optional[str] = None, index: int = 0) -> Dict[str, Any]:
    """Decode one ``cleft.Frame`` message into ``step``, ``time``, ``positions`` (N, 3),
    ``stresses`` (S, 3), ``bar_forces`` (B,) and ``states`` (T,) (views into ``data``)."""
    where = f"/frame[{index}]"
    if len(data) < _FRAME_HEADER.size:
        raise InputError(f"message has {len(data)} bytes, the header needs 40", path=path, field=where)
    magic, version, step, time, npos, nst, nbf, nsta = _FRAME_HEADER.unpack_from(data)
    if magic != b"CLFR" or version != LAYOUT_VERSION:
        raise InputError(
            f"magic {magic!r} version {version}; this reader knows b'CLFR' version {LAYOUT_VERSION}",
            path=path,
            field=where,
        )
    n_f64 = 3 * npos + 3 * nst + nbf
    need = _FRAME_HEADER.size + 8 * n_f64 + nsta
    if len(data) != need:
        raise InputError(f"message has {len(data)} bytes, the header says {need}", path=path, field=where)
    f = np.frombuffer(data, dtype="<f8", count=n_f64, offset=_FRAME_HEADER.size)
    states = np.frombuffer(data, dtype=np.uint8, count=nsta, offset=_FRAME_HEADER.size + 8 * n_f64)
    return {
        "step": int(step),
        "time": float(time),
        "positions": f[: 3 * npos].reshape(npos, 3),
        "stresses": f[3 * npos : 3 * npos + 3 * nst].reshape(nst, 3),
        "bar_forces": f[3 * npos + 3 * nst :],
        "states": states,
    }


def _series(rows: List[Dict[str, Any]]) -> Dict[str, NDArray[Any]]:
    """Columns of JSON rows (union of the keys; a missing or null value is NaN; ``step`` int64)."""
    keys: List[str] = []
    for r in rows:
        for k in r:
            if k not in keys:
                keys.append(k)
    out = {}
    for k in keys:
        vals = [r.get(k) for r in rows]
        arr = np.array([math.nan if v is None else v for v in vals], dtype=float)
        if k == "step":
            out[k] = arr.astype(np.int64)
        else:
            out[k] = arr
    return out


def read_run(path: Union[str, Path], *, every: int = 1) -> Run:
    """Read an MCAP run file written by cleft into a :class:`Run` of numpy arrays.

    ``every`` keeps every k-th frame (1: all) to bound memory on long full-size runs; energies
    and metrics are always read completely. A finished file is read through its index; a
    ``.partial`` file left by a killed process (no summary section) is read as far as it is
    intact and gives ``complete = False``. Errors (missing file, not an MCAP, a message that
    does not match its layout) raise :class:`~cleft.InputError` naming the file and the channel.
    """
    from mcap.exceptions import McapError
    from mcap.reader import make_reader

    p = str(path)
    if every < 1:
        raise InputError(f"is {every}; use 1 (every frame) or more", field="every")
    try:
        fh = open(p, "rb")
    except OSError as e:
        raise InputError(f"cannot open the run file: {e.strerror}", path=p) from None

    with fh:
        try:
            got = _collect(make_reader(fh), p, every, sequential=False)
        except InputError:
            raise
        except (McapError, EOFError, struct.error, ValueError, KeyError):
            # No valid summary/footer (a .partial of a killed run): read sequentially from
            # the start and keep every record that is intact.
            from mcap.reader import NonSeekingReader

            fh.seek(0)
            got = _collect(NonSeekingReader(fh, validate_crcs=True), p, every, sequential=True)
    topo, frames, energies, metrics, metadata, truncated = got
    if topo is None:
        raise InputError("has no /topology message; is this a cleft run file?", path=p)

    n_nodes = topo["n_nodes"]
    n_tri = len(topo["triangles"])
    n_bar = len(topo["bars"])
    F = len(frames)
    has_stress = any(len(f["stresses"]) for f in frames)
    has_state = any(len(f["states"]) for f in frames)
    has_force = any(len(f["bar_forces"]) for f in frames)
    positions = np.empty((F, n_nodes, 3))
    stresses = np.full((F, n_tri if has_stress else 0, 3), np.nan)
    states = np.full((F, n_tri if has_state else 0), -1, dtype=np.int8)
    forces = np.full((F, n_bar if has_force else 0), np.nan)
    for i, f in enumerate(frames):
        where = f"/frame[{i * every}]"
        if len(f["positions"]) != n_nodes:
            raise InputError(
                f"has {len(f['positions'])} positions, the topology has {n_nodes} nodes",
                path=p,
                field=where,
            )
        positions[i] = f["positions"]
        for name, arr, dst, n in (
            ("stresses", f["stresses"], stresses, n_tri),
            ("states", f["states"], states, n_tri),
            ("bar_forces", f["bar_forces"], forces, n_bar),
        ):
            if len(arr):
                if len(arr) != n:
                    raise InputError(
                        f"has {len(arr)} {name}, the topology has {n}", path=p, field=where
                    )
                dst[i] = arr
    summary = metadata.get("cleft.summary", {})
    return Run(
        path=p,
        times=np.array([f["time"] for f in frames], dtype=float),
        steps=np.array([f["step"] for f in frames], dtype=np.int64),
        positions=positions,
        stresses=stresses,
        states=states,
        bar_forces=forces,
        triangles=topo["triangles"],
        bars=topo["bars"],
        n_nodes=n_nodes,
        energies=_series(energies),
        metrics=_series(metrics),
        summary=summary,
        run_info=metadata.get("cleft.run", {}),
        complete=(summary.get("complete") == "true") and not truncated,
    )


def _collect(reader: Any, p: str, every: int, *, sequential: bool):
    """Decode the messages and metadata of one reader. With ``sequential`` a read error ends
    the pass (the rest of a truncated file is lost) instead of propagating."""
    from mcap.exceptions import McapError

    topo: Optional[Dict[str, Any]] = None
    frames: List[Dict[str, Any]] = []
    energies: List[Dict[str, Any]] = []
    metrics: List[Dict[str, Any]] = []
    metadata: Dict[str, Dict[str, str]] = {}
    truncated = False
    n_frame_msgs = 0
    try:
        # Sequential reads keep file order (the recorder writes in log-time order anyway):
        # mcap would otherwise buffer everything to sort it and lose it all at a truncation.
        for _schema, channel, message in reader.iter_messages(
            topics=["/topology", "/frame", "/energies", "/metrics"], log_time_order=not sequential
        ):
            t = channel.topic
            if t == "/frame":
                if n_frame_msgs % every == 0:
                    frames.append(decode_frame(bytes(message.data), path=p, index=n_frame_msgs))
                n_frame_msgs += 1
            elif t == "/topology":
                topo = decode_topology(bytes(message.data), path=p)
            else:
                try:
                    obj = json.loads(message.data)
                except ValueError as e:
                    raise InputError(f"message is not JSON: {e}", path=p, field=t) from None
                (energies if t == "/energies" else metrics).append(obj)
    except InputError:
        raise
    except (McapError, EOFError, struct.error, ValueError, KeyError) as e:
        if not sequential:
            raise
        if topo is None:
            hint = (
                "; a run file cut before its first chunk was flushed holds no data"
                if isinstance(e, EOFError) or type(e).__name__ == "EndOfFile"
                else ""
            )
            raise InputError(
                f"not a readable MCAP run file ({type(e).__name__}: {e}){hint}", path=p
            ) from None
        truncated = True
    if not truncated:
        try:
            for rec in reader.iter_metadata():
                metadata[rec.name] = dict(rec.metadata)
        except (McapError, EOFError, struct.error, ValueError, KeyError):
            if not sequential:
                raise
            truncated = True
    return topo, frames, energies, metrics, metadata, truncated
