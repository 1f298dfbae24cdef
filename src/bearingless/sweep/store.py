"""Sweep store: an SQLite file that a running sweep appends to, one transaction a chunk.

A sweep writes its points into the store as its chunks complete
(:func:`bearingless.sweep.run.sweep`, ``store=``): saving a chunk costs in proportion to
the chunk, never to the sweep, and a crash at any instant loses at most the chunks in
flight. SQLite (the standard library's :mod:`sqlite3`) makes each chunk one atomic
transaction; a process killed inside one leaves its rollback journal
(``NAME-journal``), which the next opening of the store rolls back and removes, so
what was committed is never corrupted. Why SQLite rather than Parquet or netCDF:
``docs/sweeps.md``, "The sweep store".

Tables, tidy (one row per observation; the columns of ``docs/sweeps.md``):

* ``points``: one row per computed point: ``point`` (global index), ``line`` (row of a
  grid), each varied and linked key by its configuration name, ``status``, ``error``,
  ``iterations``, ``residual``, ``rotor_speed``, ``frame``, ``warnings`` (joined by
  ``" | "``), ``weight.<dof>`` (the participation weights, NULL for a failed point);
* ``modes``: one row per converged point and mode: ``point``, ``mode``, ``track``,
  ``track_label``, ``mac``, ``label``, ``sigma``, ``omega``, ``damping_ratio``,
  ``frequency_per_rev``, ``participation.<dof>``;
* ``results``: a view, ``points`` joined with ``modes`` (failed points once, their mode
  columns NULL), in the columns and order of the CSV export's table;
* ``lines``: the tracking of each row (``line``, ``labels``, ``ambiguous``, ``swaps``,
  ``refined``: JSON lists, global point indices), saved with the chunk that tracked it
  or at the end;
* ``vectors``: the eigenvectors (``point``, ``mode``, ``vector``: the complex128 bytes
  of the displacement part), kept while the sweep runs (the tracking of a resumed sweep
  needs them) and after it only when asked (``vectors=True``, ``--vectors``);
* ``meta``: ``format``, ``version``, ``config`` (the resolved base configuration,
  TOML), ``header`` (JSON: keys, axes, grid, links, shape, chunk size, dof names,
  complete, vectors).

Points go in as the sweep has them (:meth:`SweepStore.append_points`, from their arrays:
a running sweep's chunks, and :func:`write_store` for a whole result) and come out as
the plain records of :mod:`bearingless.sweep.files` (points as dicts), so that a store,
a CSV file and a JSON file hold the same thing; floats are stored as IEEE doubles and
read back bit for bit (NaN is stored as NULL and read as None, as the JSON files do).
"""

from __future__ import annotations

import csv
import json
import math
import os
import sqlite3
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from contextlib import closing, contextmanager, suppress
from pathlib import Path
from typing import TYPE_CHECKING, Any, TypeVar

import numpy as np

from ..config import Config, config_from_toml, dumps_toml
from ..errors import ConfigError
from ..io import atomic_open, json_document, jsonable, remove_stale_temporaries
from ..version import __version__
from .files import FORMAT, MODE_COLUMNS, POINT_COLUMNS, WARNING_SEPARATOR, SweepRecords

if TYPE_CHECKING:
    from .result import PointResult

__all__ = [
    "STORE_SUFFIXES",
    "SweepStore",
    "discard_if_empty",
    "is_store",
    "read_store",
    "settle",
    "write_store",
]

#: File names that hold a store (``--out x.sqlite``); anything else is CSV or JSON.
STORE_SUFFIXES = (".sqlite", ".sqlite3", ".db")

_R = TypeVar("_R")

#: The mode columns of the CSV's table after ``mode`` (a key column of its own here).
_MODE_COLUMNS = MODE_COLUMNS[1:]


def is_store(path: str | os.PathLike[str]) -> bool:
    """Return whether ``path`` names a store by its suffix.

    Parameters
    ----------
    path
        A file name.

    Returns
    -------
    bool
        True for :data:`STORE_SUFFIXES` (any case).
    """
    return Path(path).suffix.lower() in STORE_SUFFIXES


def settle(path: str | os.PathLike[str]) -> None:
    """Roll back what a killed writer left of its last transaction, and remove its journal.

    Taking the write lock once makes SQLite roll a hot journal back (and delete it); a
    journal that is still there afterwards was never hot (a writer killed while creating
    it, before its header was written) and holds nothing: it is removed. Call this
    before using a store that a killed process may have written, with no other process
    writing it.

    Parameters
    ----------
    path
        The store's file (absent: nothing to do).
    """
    target = Path(path)
    journal = target.with_name(target.name + "-journal")
    if not target.is_file():
        journal.unlink(missing_ok=True)
        return
    with (
        closing(sqlite3.connect(target, isolation_level=None)) as db,
        suppress(sqlite3.DatabaseError),  # not SQLite: not ours
    ):
        db.execute("BEGIN IMMEDIATE")
        db.execute("ROLLBACK")
    journal.unlink(missing_ok=True)


def discard_if_empty(path: str | os.PathLike[str]) -> bool:
    """Remove a store that holds nothing: killed before its first commit.

    A process killed while creating a store leaves the file (and its journal) without
    the ``meta`` table; opening it rolls the journal back, and the empty file is then
    removed.

    Parameters
    ----------
    path
        The store's file (absent: nothing to do).

    Returns
    -------
    bool
        Whether it was removed (False for a store with a ``meta`` table, or a file that
        is not SQLite: not ours to remove).
    """
    target = Path(path)
    if not target.is_file():
        return False
    settle(target)
    with closing(sqlite3.connect(target)) as db:
        try:
            tables = {name for (name,) in db.execute("SELECT name FROM sqlite_master")}
        except sqlite3.DatabaseError:
            return False  # not SQLite at all: not ours to remove
    if "meta" in tables:
        return False
    target.unlink()
    target.with_name(target.name + "-journal").unlink(missing_ok=True)
    return True


def _quote(name: str) -> str:
    """Return an SQL identifier for ``name`` (keys and dofs have dots)."""
    return '"' + name.replace('"', '""') + '"'


def _connect(path: Path, create: bool = False) -> sqlite3.Connection:
    """Open the store's file (``create``: or make it; else a missing file is an error)."""
    if not create and not path.is_file():
        raise ConfigError(f"cannot open {path}: no such file")
    db = sqlite3.connect(path, isolation_level=None)  # transactions explicit, below
    db.execute("PRAGMA foreign_keys = OFF")
    return db


@contextmanager
def _transaction(db: sqlite3.Connection) -> Iterator[sqlite3.Connection]:
    db.execute("BEGIN IMMEDIATE")
    try:
        yield db
    except BaseException:
        db.execute("ROLLBACK")
        raise
    db.execute("COMMIT")


class SweepStore:
    """An open store: append the points of each chunk, then finish with the tracking.

    Use :meth:`create` for a new sweep and :meth:`open` to continue one; close it (or
    use it as a context manager) when done.

    Parameters
    ----------
    path
        The store's file.
    db
        Its open connection.
    header
        The sweep's header (see the module notes).
    """

    def __init__(self, path: Path, db: sqlite3.Connection, header: dict[str, Any]) -> None:
        self.path = path
        self._db = db
        self.header = header

    # ------------------------------------------------------------------ opening

    @classmethod
    def create(
        cls,
        path: str | os.PathLike[str],
        config: Config,
        header: Mapping[str, Any],
        parameter_keys: Sequence[str],
    ) -> SweepStore:
        """Create a new, empty store at ``path`` (which must not exist).

        Parameters
        ----------
        path
            The file to create; its directory must exist.
        config
            The resolved base configuration.
        header
            ``keys, axes, grid, links, shape, chunk_size``; the store keeps
            ``complete``, ``dof_names`` and ``vectors``.
        parameter_keys
            The varied and linked keys: the parameter columns of ``points``.

        Returns
        -------
        SweepStore
            Open for :meth:`append` and :meth:`append_points`.
        """
        target = Path(path)
        if target.exists():
            raise ConfigError(f"{target}: exists; a new store needs a new file")
        remove_stale_temporaries(target)
        db = _connect(target, create=True)
        head = {
            **{k: v for k, v in header.items() if k not in ("complete", "dof_names")},
            "complete": False,
            "dof_names": [],
            "parameter_keys": list(parameter_keys),
        }
        columns = "".join(f"{_quote(k)} REAL, " for k in parameter_keys)
        with _transaction(db):
            db.execute("CREATE TABLE meta (name TEXT PRIMARY KEY, value TEXT)")
            db.execute(
                "CREATE TABLE points (point INTEGER PRIMARY KEY, line INTEGER, "
                + columns
                + "status TEXT, error TEXT, iterations INTEGER, residual REAL, "
                "rotor_speed REAL, frame TEXT, warnings TEXT)"
            )
            db.execute(
                "CREATE TABLE vectors (point INTEGER, mode INTEGER, vector BLOB, "
                "PRIMARY KEY (point, mode)) WITHOUT ROWID"
            )
            db.execute(
                "CREATE TABLE lines (line INTEGER PRIMARY KEY, labels TEXT, ambiguous TEXT, "
                "swaps TEXT, refined TEXT)"
            )
            db.execute(
                "CREATE TABLE boundaries (line INTEGER, track_label TEXT, kind TEXT, "
                "point_before INTEGER, point_after INTEGER, position REAL, "
                "parameters TEXT, sigma REAL, omega REAL, frequency_per_rev REAL, "
                "rotor_speed REAL, residual REAL, evaluations INTEGER, error TEXT)"
            )
            db.executemany(
                "INSERT INTO meta VALUES (?, ?)",
                [
                    ("format", FORMAT),
                    ("version", __version__),
                    ("config", dumps_toml(config)),
                    ("header", json.dumps(jsonable(head), allow_nan=False)),
                ],
            )
        return cls(target, db, head)

    @classmethod
    def open(cls, path: str | os.PathLike[str]) -> SweepStore:
        """Open an existing store to continue its sweep (a crash's journal rolled back).

        Parameters
        ----------
        path
            The store's file.

        Returns
        -------
        SweepStore
            Open for appending and :meth:`finish`.

        Raises
        ------
        ConfigError
            If the file is not a store of this format.
        """
        target = Path(path)
        db = _connect(target)
        try:
            header = json.loads(_meta(db, target)["header"])
        except BaseException:
            db.close()
            raise
        return cls(target, db, header)

    def close(self) -> None:
        """Close the connection (the data is already committed)."""
        self._db.close()

    def __enter__(self) -> SweepStore:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # ------------------------------------------------------------------ writing

    def _row_length(self) -> int:
        shape = self.header["shape"]
        return int(shape[-1]) if self.header["grid"] else int(np.prod(shape))

    def _save_header(self) -> None:
        self._db.execute(
            "UPDATE meta SET value = ? WHERE name = 'header'",
            (json.dumps(jsonable(self.header), allow_nan=False),),
        )

    def _modes_table(self, dofs: Sequence[str]) -> None:
        """Create ``modes``, the weight columns and the ``results`` view, once."""
        if self.header["dof_names"]:
            if list(dofs) != list(self.header["dof_names"]):
                raise ConfigError(
                    f"{self.path}: the modes have coordinates {list(dofs)}, the store "
                    f"{self.header['dof_names']}"
                )
            return
        shares = ", ".join(f"{_quote('participation.' + d)} REAL" for d in dofs)
        self._db.execute(
            "CREATE TABLE modes (point INTEGER, mode INTEGER, track INTEGER, "
            "track_label TEXT, mac REAL, label TEXT, sigma REAL, omega REAL, "
            "damping_ratio REAL, frequency_per_rev REAL, "
            + shares
            + ", PRIMARY KEY (point, mode)) WITHOUT ROWID"
        )
        for d in dofs:
            self._db.execute(f"ALTER TABLE points ADD COLUMN {_quote('weight.' + d)} REAL")
        keys = self.header["parameter_keys"]
        lead = ["point", "line", *keys, *POINT_COLUMNS, "warnings"]
        self._db.execute(
            "CREATE VIEW results AS SELECT "
            + ", ".join(f"points.{_quote(c)}" for c in lead)
            + ", modes.mode, "
            + ", ".join(f"modes.{_quote(c)}" for c in _MODE_COLUMNS)
            + ", "
            + ", ".join(f"modes.{_quote('participation.' + d)}" for d in dofs)
            + ", "
            + ", ".join(f"points.{_quote('weight.' + d)}" for d in dofs)
            + " FROM points LEFT JOIN modes ON modes.point = points.point "
            "ORDER BY points.point, modes.mode"
        )
        self.header["dof_names"] = list(dofs)
        self._save_header()

    def append_points(
        self,
        points: Sequence[PointResult],
        parameters: Sequence[Mapping[str, float]],
        tracks: Mapping[int, tuple[Sequence[int], Sequence[float]]] | None = None,
        lines: Sequence[Mapping[str, Any]] = (),
        boundaries: Sequence[Mapping[str, Any]] = (),
    ) -> None:
        """Add the points of one chunk, and the tracking of its rows, in one transaction.

        Parameters
        ----------
        points
            The chunk's points (:class:`bearingless.sweep.result.PointResult`).
        parameters
            ``{key: value}`` of every varied and linked key, per point.
        tracks
            ``{point: (track of each mode, MAC into each mode)}`` of the points whose
            rows are tracked (a grid's chunk); the others are recorded by
            :meth:`finish`.
        lines
            The tracking records of the rows tracked (``line, labels, ambiguous,
            swaps, refined``).
        boundaries
            The stability boundaries located in the chunk's rows
            (:meth:`bearingless.sweep.boundaries.Boundary.to_dict`).
        """
        keys = self.header["parameter_keys"]
        row = self._row_length()
        labels = {int(r["line"]): list(r["labels"]) for r in lines}
        with _transaction(self._db):
            first = next((p.modes for p in points if p.modes is not None), None)
            if first is not None:
                self._modes_table(first.dof_names)
            dofs = self.header["dof_names"]
            names = ["point", "line", *keys, *POINT_COLUMNS, "warnings"]
            names += [f"weight.{d}" for d in dofs]
            point_rows = []
            mode_rows: list[tuple[Any, ...]] = []
            vector_rows = []
            for p, values in zip(points, parameters, strict=True):
                m = p.modes
                weights = [None] * len(dofs) if m is None else m.weights.tolist()
                point_rows.append(
                    (
                        p.index,
                        p.index // row,
                        *(float(values[k]) for k in keys),
                        "ok" if p.converged else "failed",
                        p.error,
                        p.iterations,
                        _finite(p.residual),
                        _finite(p.rotor_speed),
                        p.frame,
                        WARNING_SEPARATOR.join(p.warnings) or None,
                        *weights,
                    )
                )
                if m is None:
                    continue
                ids, macs = (tracks or {}).get(p.index, ((), ()))
                line_labels = labels.get(p.index // row, [])
                sigma, omega = (-m.eigenvalues.real).tolist(), m.eigenvalues.imag.tolist()
                zeta = m.damping_ratio.tolist()
                per_rev = (m.eigenvalues.imag / p.rotor_speed).tolist()
                shares = m.participation.tolist()
                for j in range(len(m)):
                    t = ids[j] if j < len(ids) else -1
                    mode_rows.append(
                        (
                            p.index,
                            j,
                            None if t < 0 else t,
                            None if t < 0 or t >= len(line_labels) else line_labels[t],
                            _finite(macs[j]) if j < len(macs) else None,
                            m.labels[j],
                            sigma[j],
                            omega[j],
                            _finite(zeta[j]),
                            _finite(per_rev[j]),
                            *shares[j],
                        )
                    )
                columns = np.ascontiguousarray(m.vectors.T, "<c16")  # row j: mode j's vector
                vector_rows += [(p.index, j, columns[j].tobytes()) for j in range(len(m))]
            _insert(self._db, "points", names, point_rows)
            if mode_rows:
                mode_names = ["point", "mode", *_MODE_COLUMNS]
                mode_names += [f"participation.{d}" for d in dofs]
                _insert(self._db, "modes", mode_names, mode_rows)
                _insert(self._db, "vectors", ["point", "mode", "vector"], vector_rows)
            self._add_lines(lines)
            _insert(
                self._db,
                "boundaries",
                [
                    "line", "track_label", "kind", "point_before", "point_after", "position",
                    "parameters", "sigma", "omega", "frequency_per_rev", "rotor_speed",
                    "residual", "evaluations", "error",
                ],
                [
                    (
                        b["line"], b["label"], b["kind"], b["bracket"][0], b["bracket"][1],
                        b["position"], json.dumps(b["values"]), b["sigma"], b["omega"],
                        b["frequency_per_rev"], b["rotor_speed"], b["residual"],
                        b["evaluations"], b["error"],
                    )
                    for b in boundaries
                ],
            )  # fmt: skip

    def _add_lines(self, lines: Iterable[Mapping[str, Any]]) -> None:
        self._db.executemany(
            "INSERT OR REPLACE INTO lines VALUES (?, ?, ?, ?, ?)",
            [
                (
                    int(r["line"]),
                    *(json.dumps(jsonable(list(r[k]))) for k in _LINE_FIELDS),
                )
                for r in lines
            ],
        )

    def finish(
        self,
        tracks: Mapping[int, tuple[Sequence[int], Sequence[float]]],
        tracking: Sequence[Mapping[str, Any]],
        *,
        vectors: bool,
    ) -> None:
        """Record the rest of the tracking and mark the sweep complete, in one transaction.

        Parameters
        ----------
        tracks
            ``{point: (track of each mode, MAC of the step into each mode)}`` of the
            points not tracked when their chunk was saved.
        tracking
            The records of the rows not saved yet (``line, labels, ambiguous, swaps,
            refined``).
        vectors
            Keep the eigenvectors (else they are deleted and the file compacted).
        """
        labels = {int(r["line"]): list(r["labels"]) for r in tracking}
        row = self._row_length()
        with _transaction(self._db):
            if self.header.get("dof_names") and tracks:
                self._db.executemany(
                    "UPDATE modes SET track = ?, track_label = ?, mac = ? "
                    "WHERE point = ? AND mode = ?",
                    [
                        (
                            None if t < 0 else t,
                            None if t < 0 else labels[i // row][t],
                            _finite(m),
                            i,
                            j,
                        )
                        for i, (ts, ms) in tracks.items()
                        for j, (t, m) in enumerate(zip(ts, ms, strict=True))
                    ],
                )
            self._add_lines(tracking)
            if not vectors:
                self._db.execute("DELETE FROM vectors")
            self.header["complete"] = True
            self.header["vectors"] = vectors
            self._save_header()
        if not vectors:
            self._db.execute("VACUUM")  # give the vectors' pages back to the file system

    # ------------------------------------------------------------------ reading

    def done(self) -> int:
        """Return the number of points stored.

        Returns
        -------
        int
            Converged and failed points of the committed chunks.
        """
        (count,) = self._db.execute("SELECT COUNT(*) FROM points").fetchone()
        return int(count)

    def chunk_starts(self, step: int) -> set[int]:
        """Return the first point of each chunk saved (chunks of ``step`` points).

        Parameters
        ----------
        step
            Points per chunk (:attr:`bearingless.sweep.plan.Plan.chunk_step`).

        Returns
        -------
        set of int
            A chunk is saved whole or not at all, so any of its points marks it.
        """
        rows = self._db.execute("SELECT DISTINCT point / ? * ? FROM points", (step, step))
        return {int(a) for (a,) in rows}

    def config_text(self) -> str:
        """Return the resolved base configuration as stored (TOML).

        Returns
        -------
        str
            The text :func:`bearingless.config.dumps_toml` wrote.
        """
        (text,) = self._db.execute("SELECT value FROM meta WHERE name = 'config'").fetchone()
        return str(text)

    def summary(self, max_per_rev: float | None = None) -> list[dict[str, Any]]:
        """Return, per track name, the range of its modes over the whole sweep.

        One SQL pass over the ``modes`` table: memory independent of the sweep's size.
        Every track that is unstable at some point is listed first (least ``sigma``
        first), then the others up to ``max_per_rev``: a summary never hides an unstable
        mode.

        Parameters
        ----------
        max_per_rev
            Stable tracks whose least frequency is above this [per rev] are left out
            (default: none left out).

        Returns
        -------
        list of dict
            ``track_label, points, min_sigma, min_point, max_sigma, unstable,
            min_per_rev, max_per_rev`` (``min_point``: the point of the least sigma).
        """
        if not self.header.get("dof_names"):
            return []
        rows = self._db.execute(
            "SELECT track_label, COUNT(*), MIN(sigma), MAX(sigma), SUM(sigma < 0), "
            "MIN(frequency_per_rev), MAX(frequency_per_rev) FROM modes "
            "WHERE track_label IS NOT NULL GROUP BY track_label"
        ).fetchall()
        out = []
        for label, count, low, high, unstable, f_low, f_high in rows:
            (point,) = self._db.execute(
                "SELECT point FROM modes WHERE track_label = ? AND sigma = ? LIMIT 1",
                (label, low),
            ).fetchone()
            out.append(
                {
                    "track_label": label,
                    "points": int(count),
                    "min_sigma": low,
                    "min_point": int(point),
                    "max_sigma": high,
                    "unstable": int(unstable),
                    "min_per_rev": f_low,
                    "max_per_rev": f_high,
                }
            )
        unstable = sorted((r for r in out if r["unstable"]), key=lambda r: r["min_sigma"])
        stable = [
            r
            for r in sorted(out, key=lambda r: r["min_per_rev"] or 0.0)
            if not r["unstable"]
            and (max_per_rev is None or (r["min_per_rev"] or 0.0) <= max_per_rev)
        ]
        return unstable + stable

    def failures(self) -> tuple[int, int, dict[str, float], str] | None:
        """Return (count, first point, its values, its message) of the failed points.

        Returns
        -------
        tuple or None
            None when no point failed.
        """
        (count,) = self._db.execute(
            "SELECT COUNT(*) FROM points WHERE status = 'failed'"
        ).fetchone()
        if not count:
            return None
        point, error = self._db.execute(
            "SELECT point, error FROM points WHERE status = 'failed' ORDER BY point LIMIT 1"
        ).fetchone()
        return int(count), int(point), self.parameters_at(int(point)), str(error)

    def boundaries(self) -> list[dict[str, Any]]:
        """Return the stability boundaries saved (``sweep_to_store(..., boundaries=True)``).

        Returns
        -------
        list of dict
            As :meth:`bearingless.sweep.boundaries.Boundary.to_dict`, by row, then track,
            then position.
        """
        names = [
            "line", "label", "kind", "before", "after", "position", "values", "sigma",
            "omega", "frequency_per_rev", "rotor_speed", "residual", "evaluations", "error",
        ]  # fmt: skip
        out = []
        for row in self._db.execute("SELECT * FROM boundaries ORDER BY line, rowid"):
            record = dict(zip(names, row, strict=True))
            record["bracket"] = [record.pop("before"), record.pop("after")]
            record["values"] = json.loads(record["values"])
            out.append(record)
        return out

    def parameters_at(self, point: int) -> dict[str, float]:
        """Return the varied and linked values of one stored point.

        Parameters
        ----------
        point
            Its global index.

        Returns
        -------
        dict
            ``{key: value}``.
        """
        keys = self.header["parameter_keys"]
        row = self._db.execute(
            f"SELECT {', '.join(map(_quote, keys))} FROM points WHERE point = ?", (point,)
        ).fetchone()
        return dict(zip(keys, row, strict=True))

    def records(self) -> SweepRecords:
        """Return everything stored as plain records.

        Returns
        -------
        SweepRecords
            The points of the committed chunks (pending points absent).
        """
        return _records(self._db, self.path)

    def export(self, path: str | os.PathLike[str], *, vectors: bool = False) -> Path:
        """Write the stored sweep as CSV (``.csv``) or JSON, atomically, streaming.

        The same formats as :func:`bearingless.sweep.files.write_records`, read from the
        tables chunk by chunk: memory does not grow with the sweep.

        Parameters
        ----------
        path
            Target file; its directory must exist.
        vectors
            Write the eigenvectors (the store must have them).

        Returns
        -------
        pathlib.Path
            The path written.
        """
        target = Path(path)
        with atomic_open(target) as f:
            if target.suffix.lower() == ".csv":
                _export_csv(self._db, self.header, f, vectors)
            else:
                _export_json(self._db, self.path, f, vectors)
        return target


_LINE_FIELDS = ("labels", "ambiguous", "swaps", "refined")


def _insert(db: sqlite3.Connection, table: str, names: Sequence[str], rows: list[Any]) -> None:
    if rows:
        db.executemany(
            f"INSERT INTO {table} ({', '.join(map(_quote, names))}) "
            f"VALUES ({', '.join('?' * len(names))})",
            rows,
        )


def _finite(x: Any) -> float | None:
    """Return a float, or None (SQL NULL) for NaN and None."""
    if x is None:
        return None
    x = float(x)
    return x if math.isfinite(x) else None


def _meta(db: sqlite3.Connection, path: Path) -> dict[str, str]:
    try:
        meta = dict(db.execute("SELECT name, value FROM meta").fetchall())
    except sqlite3.DatabaseError as error:
        raise ConfigError(f"{path}: not a sweep store ({error})") from None
    if meta.get("format") != FORMAT:
        raise ConfigError(f"{path}: not a sweep store of format {FORMAT!r}")
    return meta


def _file_header(header: Mapping[str, Any]) -> dict[str, Any]:
    """Return the header that the CSV and JSON files carry, in their order of keys."""
    order = ("keys", "axes", "grid", "links", "shape", "chunk_size", "complete", "dof_names")
    return {k: header[k] for k in order}


def _tracking(db: sqlite3.Connection) -> list[dict[str, Any]]:
    return [
        {"line": line, **{k: json.loads(v) for k, v in zip(_LINE_FIELDS, rest, strict=True)}}
        for line, *rest in db.execute(
            f"SELECT line, {', '.join(_LINE_FIELDS)} FROM lines ORDER BY line"
        )
    ]


def _vector_pairs(blob: bytes) -> list[list[float]]:
    return [[z.real, z.imag] for z in np.frombuffer(blob, dtype="<c16").tolist()]


def _point_rows(db: sqlite3.Connection, header: Mapping[str, Any]) -> Iterator[dict[str, Any]]:
    """Yield the record of each stored point in order, its modes included, streaming."""
    keys = header["parameter_keys"]
    dofs = header["dof_names"]
    names = ["point", *keys, *POINT_COLUMNS, "warnings", *(f"weight.{d}" for d in dofs)]
    mode_names = ["point", "mode", *_MODE_COLUMNS, *(f"participation.{d}" for d in dofs)]
    modes = (
        db.execute(
            f"SELECT {', '.join(map(_quote, mode_names))}, vectors.vector FROM modes "
            "LEFT JOIN vectors USING (point, mode) ORDER BY point, mode"
        )
        if dofs
        else iter(())
    )
    pending = next(modes, None)
    n_keys = len(keys)
    for row in db.execute(f"SELECT {', '.join(map(_quote, names))} FROM points ORDER BY point"):
        index = row[0]
        status, error, iterations, residual, speed, frame, warnings = row[1 + n_keys : 8 + n_keys]
        record: dict[str, Any] = {
            "index": index,
            "parameters": dict(zip(keys, row[1 : 1 + n_keys], strict=True)),
            "status": status,
            "error": error,
            "iterations": iterations,
            "residual": residual,
            "rotor_speed": speed,
            "frame": frame,
            "warnings": warnings.split(WARNING_SEPARATOR) if warnings else [],
        }
        if status == "ok" and dofs:
            record["weights"] = list(row[8 + n_keys :])
            record["modes"] = []
            while pending is not None and pending[0] == index:
                values = dict(zip(mode_names, pending[:-1], strict=True))
                mode: dict[str, Any] = {c: values[c] for c in _MODE_COLUMNS if c != "track_label"}
                mode["track"] = -1 if values["track"] is None else values["track"]
                mode["participation"] = {d: values[f"participation.{d}"] for d in dofs}
                if pending[-1] is not None:
                    mode["vector"] = _vector_pairs(pending[-1])
                record["modes"].append(mode)
                pending = next(modes, None)
        yield record


def _records(db: sqlite3.Connection, path: Path) -> SweepRecords:
    meta = _meta(db, path)
    header = json.loads(meta["header"])
    config = config_from_toml(meta["config"], os.fspath(path))
    points = list(_point_rows(db, header))
    return SweepRecords(
        config=config,
        header=_file_header(header),
        parameter_keys=tuple(header["parameter_keys"]),
        points=points,
        tracking=_tracking(db) if header["complete"] else [],
    )


def _export_csv(db: sqlite3.Connection, header: Mapping[str, Any], f: Any, vectors: bool) -> None:
    meta = dict(db.execute("SELECT name, value FROM meta").fetchall())
    f.write(f"# bearingless {meta['version']}\n# resolved configuration:\n")
    for line in meta["config"].splitlines():
        f.write(f"#   {line}".rstrip() + "\n")
    tagged = {"format": FORMAT, **_file_header(header)}
    f.write(f"# sweep: {json.dumps(jsonable(tagged), allow_nan=False)}\n")
    for record in _tracking(db):
        f.write(f"# tracking: {json.dumps(jsonable(record), allow_nan=False)}\n")
    writer = csv.writer(f, lineterminator="\n")
    keys, dofs = header["parameter_keys"], header["dof_names"]
    columns = ["point", "line", *keys, *POINT_COLUMNS, "warnings", "mode", *_MODE_COLUMNS]
    columns += [f"participation.{d}" for d in dofs] + [f"weight.{d}" for d in dofs]
    if not dofs:  # no point converged: the table of failed points alone
        writer.writerow(columns)
        lead = ["point", "line", *keys, *POINT_COLUMNS, "warnings"]
        cursor = db.execute(f"SELECT {', '.join(map(_quote, lead))} FROM points ORDER BY point")
        writer.writerows(row + (None,) * (len(columns) - len(lead)) for row in cursor)
        return
    if not vectors:
        writer.writerow(columns)
        writer.writerows(db.execute("SELECT * FROM results"))
        return
    writer.writerow(columns + [f"vector.{d}.{part}" for d in dofs for part in ("re", "im")])
    cursor = db.execute(
        "SELECT results.*, vectors.vector FROM results LEFT JOIN vectors "
        "ON vectors.point = results.point AND vectors.mode = results.mode"
    )
    empty = (None,) * (2 * len(dofs))
    for *row, blob in cursor:
        if blob is None:
            writer.writerow((*row, *empty))
            continue
        v = np.frombuffer(blob, dtype="<c16")
        writer.writerow((*row, *np.column_stack([v.real, v.imag]).ravel().tolist()))


def _export_json(db: sqlite3.Connection, path: Path, f: Any, vectors: bool) -> None:
    meta = _meta(db, path)
    header = json.loads(meta["header"])
    config = config_from_toml(meta["config"], os.fspath(path))
    sweep = {"format": FORMAT, **_file_header(header)}
    f.write('{\n  "sweep": ' + json.dumps(jsonable(sweep), allow_nan=False) + ',\n  "points": [')
    for n, record in enumerate(_point_rows(db, header)):
        if not vectors:
            for mode in record.get("modes", ()):
                mode.pop("vector", None)
        # plain types from SQLite already, NaN read as None: no conversion needed
        f.write(("\n    " if n == 0 else ",\n    ") + json.dumps(record, allow_nan=False))
    f.write('\n  ],\n  "tracking": ' + json.dumps(jsonable(_tracking(db)), allow_nan=False))
    provenance = json_document({}, config)["provenance"]
    f.write(',\n  "provenance": ' + json.dumps(jsonable(provenance), allow_nan=False) + "\n}\n")


def read_store(path: str | os.PathLike[str], build: Callable[[SweepRecords], _R]) -> _R:
    """Read a store and build the caller's object from its records.

    Parameters
    ----------
    path
        A store (complete, or partial: the points of its committed chunks).
    build
        Makes the object from the records (:func:`bearingless.sweep.result.read_sweep`).

    Returns
    -------
    object
        What ``build`` returns.

    Raises
    ------
    ConfigError
        If the file is missing, not a store of this format, or inconsistent.
    """
    target = Path(path)
    if not target.is_file():
        raise ConfigError(f"cannot read {target}: no such file")
    with closing(_connect(target)) as db:
        try:
            records = _records(db, target)
        except (KeyError, ValueError, TypeError, sqlite3.DatabaseError) as error:
            if isinstance(error, ConfigError):
                raise
            raise ConfigError(f"{target}: not a readable sweep store ({error!r})") from None
    return build(records)


def write_store(
    path: str | os.PathLike[str],
    config: Config,
    header: Mapping[str, Any],
    parameter_keys: Sequence[str],
    points: Sequence[PointResult],
    parameters: Sequence[Mapping[str, float]],
    *,
    tracks: Mapping[int, tuple[Sequence[int], Sequence[float]]] | None = None,
    tracking: Sequence[Mapping[str, Any]] | None = None,
    vectors: bool,
) -> Path:
    """Write a whole sweep as a store, atomically (a temporary file, then renamed).

    The same transactions as a running sweep's (:meth:`SweepStore.append_points`, then
    :meth:`SweepStore.finish` for a tracked sweep).

    Parameters
    ----------
    path
        The target (replaced if it exists).
    config, header, parameter_keys
        As :meth:`SweepStore.create`.
    points, parameters
        The computed points and their varied and linked values, as
        :meth:`SweepStore.append_points`.
    tracks, tracking
        The tracks of every mode and the records of every row, of a tracked sweep
        (None: a partial one, left unfinished with its eigenvectors).
    vectors
        Keep the eigenvectors of a tracked sweep.

    Returns
    -------
    pathlib.Path
        The path written.
    """
    target = Path(path)
    temporary = target.with_name(f".{target.name}.{os.getpid()}.tmp")
    with suppress(FileNotFoundError):
        temporary.unlink()
    try:
        with SweepStore.create(temporary, config, header, parameter_keys) as store:
            if points:
                store.append_points(points, parameters)
            if tracking is not None:
                store.finish(tracks or {}, tracking, vectors=vectors)
        os.replace(temporary, target)
    except BaseException:
        with suppress(FileNotFoundError):
            temporary.unlink()
        raise
    return target
