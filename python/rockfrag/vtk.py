"""VTK XML writers for ParaView: polyhedra, line sets and time series.

Written by hand (a few lines of XML with base64 binary arrays) so that the package needs no
VTK or meshio at run time. Every writer writes to a temporary name and renames, so a killed
run never leaves a half-written file.

- :func:`write_polyhedra` ``(path, polyhedra, cell_data=None)`` -> ``.vtu`` unstructured grid,
  one ``VTK_POLYHEDRON`` cell per body, with per-cell data arrays.
- :func:`write_lines` ``(path, starts, ends, cell_data=None)`` -> ``.vtu`` of ``VTK_LINE`` cells
  (e.g. contact force chains, one line per contact, with per-line data).
- :func:`write_pvd` ``(path, datasets)`` -> ``.pvd`` collection: a time series of ``.vtu`` files.
- :func:`read_vtu` ``(path)`` -> the arrays of a ``.vtu`` written here (for tests and checks).
"""
from __future__ import annotations

import base64
import os
import xml.etree.ElementTree as ET
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path

import numpy as np

from rockfrag._files import write_atomic

VTK_LINE = 3
VTK_POLYHEDRON = 42

_VTK_TYPES = {
    np.dtype(np.float64): "Float64",
    np.dtype(np.float32): "Float32",
    np.dtype(np.int64): "Int64",
    np.dtype(np.int32): "Int32",
    np.dtype(np.uint8): "UInt8",
}
_NUMPY_TYPES = {name: dtype for dtype, name in _VTK_TYPES.items()}


def _encode(values: np.ndarray) -> str:
    """Inline binary DataArray payload: base64 of (UInt64 byte count, little-endian data)."""
    raw = np.ascontiguousarray(values).astype(values.dtype.newbyteorder("<"), copy=False).tobytes()
    return base64.b64encode(np.uint64(len(raw)).tobytes() + raw).decode("ascii")


def _data_array(parent: ET.Element, name: str, values: np.ndarray, components: int = 1) -> None:
    values = np.asarray(values)
    if values.dtype == np.bool_:
        values = values.astype(np.uint8)
    elif values.dtype.kind in "iu" and values.dtype not in _VTK_TYPES:
        values = values.astype(np.int64)
    elif values.dtype.kind == "f" and values.dtype not in _VTK_TYPES:
        values = values.astype(np.float64)
    if values.dtype not in _VTK_TYPES:
        raise ValueError(f"data array {name!r} has dtype {values.dtype}: must be numeric or bool")
    el = ET.SubElement(parent, "DataArray", type=_VTK_TYPES[values.dtype], Name=name,
                       NumberOfComponents=str(components), format="binary")
    el.text = _encode(values.reshape(-1))


def _cell_data(parent: ET.Element, cell_data: Mapping[str, object] | None, n_cells: int) -> None:
    if not cell_data:
        return
    block = ET.SubElement(parent, "CellData")
    for name, values in cell_data.items():
        arr = np.asarray(values)
        if arr.ndim == 0 or arr.shape[0] != n_cells or arr.ndim > 2:
            raise ValueError(f"cell_data[{name!r}] has shape {arr.shape}: must be ({n_cells},) or "
                             f"({n_cells}, k), one row per cell")
        _data_array(block, name, arr, 1 if arr.ndim == 1 else arr.shape[1])


def _write_xml(path: str | os.PathLike, root: ET.Element) -> Path:
    return write_atomic(path, ET.tostring(root, encoding="utf-8", xml_declaration=True))


def _grid(points: np.ndarray, n_cells: int) -> tuple[ET.Element, ET.Element]:
    root = ET.Element("VTKFile", type="UnstructuredGrid", version="1.0", byte_order="LittleEndian",
                      header_type="UInt64")
    piece = ET.SubElement(ET.SubElement(root, "UnstructuredGrid"), "Piece",
                          NumberOfPoints=str(len(points)), NumberOfCells=str(n_cells))
    _data_array(ET.SubElement(piece, "Points"), "Points", np.asarray(points, dtype=np.float64), 3)
    return root, piece


def _vertices_faces(body) -> tuple[np.ndarray, list[np.ndarray]]:
    if isinstance(body, tuple):
        vertices, faces = body
    else:
        vertices, faces = body.vertices, body.faces
    vertices = np.asarray(vertices, dtype=np.float64)
    if vertices.ndim != 2 or vertices.shape[1] != 3:
        raise ValueError(f"polyhedron vertices must be an (n, 3) array, got shape {vertices.shape}")
    return vertices, [np.asarray(f, dtype=np.int64) for f in faces]


def _faces_stream(faces: list[np.ndarray], offset: int) -> np.ndarray:
    """One cell's VTK faces stream: n_faces, then per face its point count and global ids."""
    lens = np.array([len(f) for f in faces], dtype=np.int64)
    out = np.empty(1 + len(lens) + int(lens.sum()), dtype=np.int64)
    out[0] = len(lens)
    count_at = 1 + np.arange(len(lens)) + np.concatenate(([0], np.cumsum(lens)[:-1]))
    out[count_at] = lens
    ids = np.ones(len(out), dtype=bool)
    ids[0] = False
    ids[count_at] = False
    out[ids] = np.concatenate(faces) + offset
    return out


def write_polyhedra(path: str | os.PathLike, polyhedra: Iterable,
                    cell_data: Mapping[str, object] | None = None) -> Path:
    """Write polyhedra as ``VTK_POLYHEDRON`` cells of one unstructured grid (``.vtu``).

    Parameters
    ----------
    path : str or Path
        Output file (``.vtu``); parent folders are created.
    polyhedra : iterable
        Bodies with ``vertices`` ((n, 3) array, m) and ``faces`` (list of vertex index arrays,
        counter-clockwise seen from outside), e.g. :class:`rockfrag.geometry.ConvexPolyhedron`,
        or ``(vertices, faces)`` tuples. Vertices are written in world coordinates as given.
    cell_data : mapping of str to array-like, optional
        Per-body data: ``name -> (m,)`` scalars or ``(m, k)`` vectors, m = number of bodies
        (e.g. ``{"id": ids, "velocity": v}``). Booleans are written as UInt8.

    Returns
    -------
    Path
        The written file. ParaView opens it directly.
    """
    bodies = [_vertices_faces(b) for b in polyhedra]
    points = [v for v, _ in bodies]
    sizes = np.array([len(v) for v in points], dtype=np.int64)
    offsets = np.cumsum(sizes, dtype=np.int64)  # each cell's points, in order, end here
    streams = [_faces_stream(faces, int(end - n)) for (_, faces), end, n in zip(bodies, offsets, sizes)]
    faces = np.concatenate(streams) if streams else np.zeros(0, np.int64)
    face_offsets = np.cumsum([len(x) for x in streams], dtype=np.int64)
    all_points = np.concatenate(points) if points else np.zeros((0, 3))
    root, piece = _grid(all_points, len(bodies))
    cells = ET.SubElement(piece, "Cells")
    _data_array(cells, "connectivity", np.arange(int(sizes.sum()), dtype=np.int64))
    _data_array(cells, "offsets", offsets)
    _data_array(cells, "types", np.full(len(bodies), VTK_POLYHEDRON, dtype=np.uint8))
    _data_array(cells, "faces", faces)
    _data_array(cells, "faceoffsets", face_offsets)
    _cell_data(piece, cell_data, len(bodies))
    return _write_xml(path, root)


def write_lines(path: str | os.PathLike, starts, ends,
                cell_data: Mapping[str, object] | None = None) -> Path:
    """Write line segments as ``VTK_LINE`` cells (``.vtu``), e.g. contact force chains.

    Parameters
    ----------
    path : str or Path
        Output file (``.vtu``).
    starts, ends : (m, 3) array-like
        End points of the m segments (m).
    cell_data : mapping of str to array-like, optional
        Per-line data, ``name -> (m,)`` or ``(m, k)`` (e.g. ``{"force": f}``, N).

    Returns
    -------
    Path
        The written file.
    """
    a = np.asarray(starts, dtype=np.float64).reshape(-1, 3)
    b = np.asarray(ends, dtype=np.float64).reshape(-1, 3)
    if a.shape != b.shape:
        raise ValueError(f"starts {a.shape} and ends {b.shape} must have the same shape (m, 3)")
    m = len(a)
    points = np.empty((2 * m, 3))
    points[0::2], points[1::2] = a, b
    root, piece = _grid(points, m)
    cells = ET.SubElement(piece, "Cells")
    _data_array(cells, "connectivity", np.arange(2 * m, dtype=np.int64))
    _data_array(cells, "offsets", np.arange(2, 2 * m + 1, 2, dtype=np.int64))
    _data_array(cells, "types", np.full(m, VTK_LINE, dtype=np.uint8))
    _cell_data(piece, cell_data, m)
    return _write_xml(path, root)


def write_pvd(path: str | os.PathLike, datasets: Sequence[tuple[float, str | os.PathLike]]) -> Path:
    """Write a ParaView collection (``.pvd``): a time series of data files.

    Parameters
    ----------
    path : str or Path
        Output file (``.pvd``).
    datasets : sequence of (time, file)
        Simulation time (s) and data file of each frame; files are referenced relative to the
        ``.pvd``'s folder when they lie below it.

    Returns
    -------
    Path
        The written file; open it in ParaView to play the series.
    """
    path = Path(path)
    root = ET.Element("VTKFile", type="Collection", version="0.1", byte_order="LittleEndian")
    coll = ET.SubElement(root, "Collection")
    for time, file in datasets:
        file = Path(file)
        try:
            rel = file.resolve().relative_to(path.parent.resolve())
        except ValueError:
            rel = file
        ET.SubElement(coll, "DataSet", timestep=repr(float(time)), group="", part="0", file=rel.as_posix())
    return _write_xml(path, root)


def _decode(el: ET.Element) -> np.ndarray:
    raw = base64.b64decode(el.text or "")
    n = int(np.frombuffer(raw[:8], dtype="<u8")[0])
    values = np.frombuffer(raw[8:8 + n], dtype=_NUMPY_TYPES[el.get("type")].newbyteorder("<"))
    k = int(el.get("NumberOfComponents", "1"))
    return values.reshape(-1, k) if k > 1 else values


def read_vtu(path: str | os.PathLike) -> dict:
    """Arrays of a ``.vtu`` written by this module (for tests and checks).

    Returns
    -------
    dict
        ``{"points": (n, 3), "cells": {name: array}, "cell_data": {name: array}}``.
    """
    piece = ET.parse(path).getroot().find("UnstructuredGrid/Piece")
    cell_data = piece.find("CellData")
    return {
        "points": _decode(piece.find("Points/DataArray")),
        "cells": {el.get("Name"): _decode(el) for el in piece.find("Cells")},
        "cell_data": {el.get("Name"): _decode(el) for el in (cell_data if cell_data is not None else [])},
    }


__all__ = ["write_polyhedra", "write_lines", "write_pvd", "read_vtu", "VTK_LINE", "VTK_POLYHEDRON"]
