"""`sphsim plot` and `sphsim export` on a small dam-break result: files exist, read back, and
hold what the result holds."""

import xml.etree.ElementTree as ET

import numpy as np
import pytest
from typer.testing import CliRunner

from sphsim.cli import app
from sphsim.post.plots import frame_arrays, surface_flags
from sphsim.post.result import open_result
from tests.conftest import CASES

runner = CliRunner()


@pytest.fixture(scope="module")
def result(tmp_path_factory):
    out = tmp_path_factory.mktemp("plots") / "db.nc"
    r = runner.invoke(app, ["run", str(CASES / "dam_break.yaml"), "--set", "solver.dx=0.04",
                            "--set", "solver.end_time=0.2", "--set",
                            "output.snapshot_interval=0.05", "--set", f"output.path={out}", "-q"])
    assert r.exit_code == 0, r.output
    return out


def test_surface_of_the_initial_column_is_its_top_row_and_free_side(result):
    res = open_result(result)
    try:
        f = frame_arrays(res, 0)
        flags = surface_flags(res, f)
        fluid = f["kind"] == 0
        dx = res.case.solver.dx
        fx, fy = f["x"][fluid], f["y"][fluid]
        truth = (fx > fx.max() - dx / 2) | (fy > fy.max() - dx / 2)
        assert np.array_equal(flags[fluid], truth)
        assert not flags[~fluid].any()
    finally:
        res.close()


def test_plot_writes_snapshot_forces_and_animation(result, tmp_path):
    import matplotlib.image as mpimg
    from PIL import Image

    r = runner.invoke(app, ["plot", str(result), "--out", str(tmp_path), "--field", "speed",
                            "--time", "0.1", "--animate", "--fps", "5"])
    assert r.exit_code == 0, r.output
    snap = tmp_path / "db_snapshot_speed_t0.10.png"
    forces = tmp_path / "db_forces.png"
    gif = tmp_path / "db_speed.gif"
    for f in (snap, forces, gif):
        assert f"wrote {f}" in r.output
        assert f.stat().st_size > 10_000
    img = mpimg.imread(snap)
    assert img.shape[0] > 300 and img.shape[1] > 1000
    with Image.open(gif) as im:
        assert im.n_frames == open_result(result).snapshots["time"].size


def test_plot_refuses_what_the_result_cannot_show(result, tmp_path):
    r = runner.invoke(app, ["plot", str(result), "--out", str(tmp_path), "--what", "gauges"])
    assert r.exit_code == 2 and "no wavemaker gauges" in r.output
    r = runner.invoke(app, ["plot", str(result), "--out", str(tmp_path), "--field", "vorticity"])
    assert r.exit_code == 2 and "--field 'vorticity'" in r.output
    r = runner.invoke(app, ["plot", str(result), "--out", str(tmp_path), "--what", "speed"])
    assert r.exit_code == 2 and "--what 'speed'" in r.output


def test_mp4_needs_ffmpeg_or_is_written(result, tmp_path):
    from matplotlib import animation

    r = runner.invoke(app, ["plot", str(result), "--out", str(tmp_path), "--what", "snapshot",
                            "--animate", "--format", "mp4"])
    if animation.FFMpegWriter.isAvailable():
        assert r.exit_code == 0 and (tmp_path / "db_p.mp4").stat().st_size > 1000
    else:
        assert r.exit_code == 2 and "MP4 needs ffmpeg" in r.output


def test_export_vtk_reads_back(result, tmp_path):
    import meshio

    r = runner.invoke(app, ["export", str(result), "--vtk", "--out", str(tmp_path)])
    assert r.exit_code == 0, r.output
    res = open_result(result)
    try:
        snaps = res.snapshots
        times = snaps["time"].values
        vtus = sorted(tmp_path.glob("db_*.vtu"))
        assert len(vtus) == times.size
        for k in (0, times.size - 1):
            m = meshio.read(vtus[k])
            s = snaps.isel(time=k)
            keep = s["kind"].values != 2
            assert m.points.shape == (int(keep.sum()), 3)
            assert np.allclose(m.points[:, 0], s["x"].values[keep])
            assert np.allclose(m.point_data["pressure"], s["p"].values[keep])
            assert np.allclose(m.point_data["velocity"][:, 1], s["v"].values[keep])
            assert np.array_equal(m.point_data["kind"], s["kind"].values[keep])
        tree = ET.parse(tmp_path / "db.pvd")
        sets = tree.getroot().findall("./Collection/DataSet")
        assert [d.get("file") for d in sets] == [v.name for v in vtus]
        assert np.allclose([float(d.get("timestep")) for d in sets], times)
    finally:
        res.close()
    r = runner.invoke(app, ["export", str(result), "--time", "0.1", "--out",
                            str(tmp_path / "one")])
    assert r.exit_code == 0 and len(list((tmp_path / "one").glob("*.vtu"))) == 1
