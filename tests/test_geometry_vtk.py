"""VTK/OBJ/STL export: files parse, and the polyhedra read back equal the ones written."""
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from rockfrag.geometry import ConvexPolyhedron, laguerre_cells, random_rock, write_obj, write_stl, write_vtk
from rockfrag.vtk import VTK_LINE, VTK_POLYHEDRON, read_vtu, write_lines, write_pvd


def _rocks():
    return [random_rock(0.5, s).translated([s, 0.0, 0.0]) for s in range(3)]


def test_polyhedra_vtu_round_trip(tmp_path):
    rocks = _rocks()
    path = write_vtk(rocks, tmp_path / "sub" / "rocks.vtu", cell_data={"velocity": np.ones((3, 3))})
    root = ET.parse(path).getroot()
    assert root.get("type") == "UnstructuredGrid"
    data = read_vtu(path)
    cells = data["cells"]
    assert list(cells["types"]) == [VTK_POLYHEDRON] * 3
    np.testing.assert_array_equal(data["cell_data"]["id"], [0, 1, 2])
    np.testing.assert_allclose(data["cell_data"]["volume"], [r.volume for r in rocks])
    assert data["cell_data"]["velocity"].shape == (3, 3)
    # Rebuild each body from the faces stream and compare with what was written.
    stream, start = cells["faces"], 0
    for k, rock in enumerate(rocks):
        end = cells["faceoffsets"][k]
        n_faces, pos, faces = stream[start], start + 1, []
        for _ in range(n_faces):
            m = stream[pos]
            faces.append(stream[pos + 1:pos + 1 + m])
            pos += 1 + m
        assert pos == end
        start = end
        assert [len(f) for f in faces] == [len(f) for f in rock.faces]
        for f_read, f_rock in zip(faces, rock.faces):
            np.testing.assert_array_equal(data["points"][f_read], rock.vertices[f_rock])
    assert not list(tmp_path.rglob("*.tmp"))


def test_tessellated_rock_and_bad_cell_data(tmp_path):
    rock = random_rock(1.0, 2)
    cells = [c for c in laguerre_cells(rock, np.random.default_rng(0).uniform(-0.4, 0.4, (20, 3)), np.zeros(20)) if c]
    data = read_vtu(write_vtk(cells, tmp_path / "cells.vtu"))
    assert data["cell_data"]["volume"].sum() == pytest.approx(rock.volume, rel=1e-10)
    with pytest.raises(ValueError, match=r"cell_data\['x'\] has shape \(2,\)"):
        write_vtk(cells, tmp_path / "bad.vtu", cell_data={"x": [1, 2]})


def test_lines_and_pvd(tmp_path):
    a = np.zeros((4, 3))
    b = np.arange(12.0).reshape(4, 3)
    p = write_lines(tmp_path / "f" / "chains_0.vtu", a, b, cell_data={"force": [1.0, 2.0, 3.0, 4.0]})
    data = read_vtu(p)
    assert list(data["cells"]["types"]) == [VTK_LINE] * 4
    np.testing.assert_array_equal(data["points"][1::2], b)
    np.testing.assert_array_equal(data["cell_data"]["force"], [1, 2, 3, 4])
    pvd = write_pvd(tmp_path / "series.pvd", [(0.0, p), (1e-3, tmp_path / "f" / "chains_1.vtu")])
    sets = ET.parse(pvd).getroot().findall("Collection/DataSet")
    assert [s.get("file") for s in sets] == ["f/chains_0.vtu", "f/chains_1.vtu"]
    assert float(sets[1].get("timestep")) == 1e-3


def test_vtk_oracle_reads_the_polyhedra(tmp_path):
    vtk = pytest.importorskip("vtk")
    rocks = _rocks()
    path = write_vtk(rocks, tmp_path / "rocks.vtu")
    reader = vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(str(path))
    reader.Update()
    grid = reader.GetOutput()
    assert grid.GetNumberOfCells() == 3
    for k, rock in enumerate(rocks):
        cell = grid.GetCell(k)
        assert cell.GetCellType() == VTK_POLYHEDRON
        assert cell.GetNumberOfFaces() == len(rock.faces)
        assert cell.GetNumberOfPoints() == len(rock.vertices)
        # VTK's own polyhedron volume (divergence theorem over our faces) and convexity test.
        assert cell.ComputeVolume() == pytest.approx(rock.volume, rel=1e-12)
        assert cell.IsConvex()
        bounds = np.array(cell.GetBounds()).reshape(3, 2)
        np.testing.assert_allclose(bounds[:, 0], rock.vertices.min(axis=0))
        np.testing.assert_allclose(bounds[:, 1], rock.vertices.max(axis=0))


def test_obj_and_stl(tmp_path):
    rock = random_rock(1.0, 9)
    obj = write_obj(rock, tmp_path / "rock.obj").read_text().splitlines()
    verts = np.array([[float(x) for x in l.split()[1:]] for l in obj if l.startswith("v ")])
    faces = [[int(i) - 1 for i in l.split()[1:]] for l in obj if l.startswith("f ")]
    np.testing.assert_array_equal(verts, rock.vertices)
    assert ConvexPolyhedron.from_points(verts).volume == pytest.approx(rock.volume, rel=1e-12)
    assert len(faces) == len(rock.faces)
    stl = write_stl(rock, tmp_path / "rock.stl").read_text()
    tri = np.array([[float(x) for x in l.split()[1:]] for l in stl.splitlines() if l.strip().startswith("vertex")])
    tri = tri.reshape(-1, 3, 3)
    # Divergence theorem over the triangles gives the volume back.
    vol = np.einsum("ij,ij->i", tri[:, 0], np.cross(tri[:, 1], tri[:, 2])).sum() / 6
    assert vol == pytest.approx(rock.volume, rel=1e-12)
