"""`sph-verify bench` on the CPU: the table's figures agree with each other and with the
seed run, the dataset holds them, bad input writes nothing."""
import pytest
import xarray as xr

from studies.cli import main

SEED_L1_RHO = 6.5366e-3  # sod-seed, summation density, as `sph-verify run sod-seed` gives it (CPU and card alike)


def test_bench_writes_consistent_rows(tmp_path, capsys):
    out = tmp_path / "b.nc"
    assert main(["bench", "--backend", "cpu", "--repeats", "2", "--n", "200", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "backend cpu" in text and "sod-seed float64" in text and "sod n=200 float64" in text
    ds = xr.open_dataset(out, engine="h5netcdf")
    assert list(ds.case.values) == ["sod-seed float64", "sod n=200 float64"]
    assert ds.particles.values[0] == 800 and ds.particles.values[1] >= 200  # sod adds its end buffers
    assert ds.attrs["backend"] == "cpu" and ds.attrs["repeats"] == 2 and ds.attrs["cpu_disk_cache"] in ("on", "off")
    assert all(ds.min_s <= ds.median_s) and all(ds.median_s <= ds.max_s)
    assert ds.particle_steps_per_s.values == pytest.approx((ds.particles * ds.steps / ds.median_s).values)
    assert ds.s_per_step.values == pytest.approx((ds.median_s / ds.steps).values)
    assert float(ds.l1_rho[0]) == pytest.approx(SEED_L1_RHO, rel=1e-4)


@pytest.mark.parametrize("args,field", [(["--repeats", "0"], "repeats = 0"), (["--n", "1"], "n = 1"),
                                        (["--split-n", "1e3", "0.5"], "split-n = 0.5")])
def test_bench_bad_input_exits_2_and_writes_nothing(tmp_path, capsys, args, field):
    assert main(["bench", "--backend", "cpu", "--out", str(tmp_path / "b.nc")] + args) == 2
    err = capsys.readouterr().err.strip()
    assert field in err and len(err.splitlines()) == 1, err
    assert not list(tmp_path.iterdir())
