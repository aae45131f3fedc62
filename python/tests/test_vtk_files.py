"""The run folder's VTI files and .pvd series as ParaView sees them: read by VTK's own XML
reader (Debian python3-vtk9, VTK 9.1, the library ParaView is built on), in every encoding,
with the same numbers as cellmatrix's reader."""

import os
import subprocess
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
import vtk
from vtk.util.numpy_support import vtk_to_numpy

import cellmatrix as cm

SOURCE = Path(os.environ.get("CELLMATRIX_SOURCE_DIR", Path(__file__).resolve().parents[2]))
BINARY = os.environ.get("CELLMATRIX_BINARY", str(SOURCE / "build" / "cellmatrix"))
NETWORK = SOURCE / "scenarios" / "ch2" / "network.toml"


def network_run(folder: Path, encoding: str) -> Path:
    subprocess.run([BINARY, "run", str(NETWORK), "--quiet", "--mcs", "2", "--out", str(folder),
                    "--set", "lattice.width=40", "--set", "lattice.height=30",
                    "--set", "output.frame_every=0", "--set", "output.vti_every=1",
                    "--set", "output.substrate_vti_every=1",
                    "--set", f"output.vti_encoding={encoding}"], check=True)
    return folder


def vtk_image(path: Path):
    reader = vtk.vtkXMLImageDataReader()
    reader.SetFileName(str(path))
    reader.Update()
    assert reader.GetErrorCode() == 0, path
    return reader.GetOutput()


@pytest.mark.parametrize("encoding", ["zlib", "base64", "ascii"])
def test_vtk_reads_every_encoding_with_our_numbers(tmp_path, encoding):
    run_dir = network_run(tmp_path / encoding, encoding)
    path = run_dir / "substrate" / "mcs_000002.vti"
    if encoding == "zlib":
        assert 'compressor="vtkZLibDataCompressor"' in path.read_text()
    image = vtk_image(path)
    assert image.GetDimensions() == (41, 31, 1)  # points: one more than sites per axis
    ours = cm.open_run(run_dir).substrate(2)
    cells, points = image.GetCellData(), image.GetPointData()
    for name in ("strain_xx_yy_xy", "stress_pa", "hydrostatic_stress_pa", "youngs_modulus_pa"):
        theirs = vtk_to_numpy(cells.GetArray(name)).reshape(ours[name].shape)
        assert np.array_equal(theirs, ours[name]), name
    u = points.GetArray("displacement_um")
    assert u.GetNumberOfComponents() == 3
    assert np.array_equal(vtk_to_numpy(u).reshape(31, 41, 3), ours["displacement_um"])
    ids = vtk_to_numpy(vtk_image(run_dir / "lattice" / "mcs_000002.vti").GetCellData()
                       .GetArray("cell_id")).reshape(30, 40)
    assert np.array_equal(ids, cm.open_run(run_dir).lattice(2))


def test_the_pvd_series_lists_every_frame_in_order(tmp_path):
    run_dir = network_run(tmp_path / "r", "zlib")
    for kind in ("lattice", "substrate"):
        root = ET.parse(run_dir / f"{kind}.pvd").getroot()
        assert root.get("type") == "Collection"
        sets = root.find("Collection").findall("DataSet")
        assert [int(s.get("timestep")) for s in sets] == [0, 1, 2]
        for s in sets:  # relative to the .pvd, each a file VTK reads
            assert vtk_image(run_dir / s.get("file")).GetNumberOfCells() == 40 * 30
