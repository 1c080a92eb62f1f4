"""The figures: each renders headless to a non-uniform image, and its curves are the
computation they show (the data are read back from the drawn lines)."""

import io
import math
import sys

import numpy as np
import pytest

pytest.importorskip("matplotlib")

import divecore
from divecore import kick_model, plots
from divecore.plots import dive as dive_figures
from divecore.plots import kicks as kick_figures
from divecore.plots import rigid as rigid_figures
from divecore.plots import sphere

L = 100.0


@pytest.fixture(scope="module")
def dive():
    return divecore.build_dive(1.5, 5, l=L, shape_time=0.25)


def _png(fig) -> np.ndarray:
    from matplotlib.image import imread

    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=60)
    data = buf.getvalue()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 1000
    return imread(io.BytesIO(data))


def _assert_not_uniform(fig):
    img = _png(fig)
    assert img.ndim == 3 and img.shape[0] > 50 and img.shape[1] > 50
    flat = img.reshape(-1, img.shape[-1])
    assert np.ptp(flat, axis=0).max() > 0.5  # real contrast, not a blank canvas
    assert len(np.unique(flat[:, :3], axis=0)) > 20


_SMALL = {"samples": 200}


@pytest.mark.parametrize("name", sorted(plots.FIGURES))
def test_every_figure_renders_headless(name):
    fig = plots.FIGURES[name].draw(**_SMALL)
    from matplotlib.figure import Figure

    assert isinstance(fig, Figure)
    _assert_not_uniform(fig)
    # every data axes is labelled (units in parentheses)
    for ax in fig.axes:
        if ax.get_visible() and ax.lines and hasattr(ax, "get_zlabel"):
            assert "(" in ax.get_xlabel() and "(" in ax.get_ylabel() and "(" in ax.get_zlabel()
        elif ax.get_visible() and ax.lines and ax.get_ylabel():
            assert "(" in ax.get_ylabel()


def test_registry_and_render(tmp_path):
    assert {"E5tk", "E5slow", "E7slow", "Lqfullcurve", "Lsphereall", "areas", "sphereY"} <= set(plots.FIGURES)
    for suffix, magic in (("png", b"\x89PNG"), ("pdf", b"%PDF"), ("svg", b"<?xml")):
        path = tmp_path / f"E5tk.{suffix}"
        plots.render("E5tk", path, samples=101)
        assert path.read_bytes().startswith(magic)
    with pytest.raises(ValueError, match="format"):
        plots.render("E5tk", tmp_path / "x.jpg")
    with pytest.raises(ValueError, match="not one of"):
        plots.render("nope", tmp_path / "x.png")


def test_missing_matplotlib_message(monkeypatch):
    monkeypatch.setitem(sys.modules, "matplotlib.figure", None)
    with pytest.raises(ImportError, match=r"pip install 'divecore\[plot\]'"):
        kick_figures.E5tk()


# --------------------------------------------------------------------------------------------------


def test_E5tk_data():
    fig = kick_figures.E5tk(l=L)
    ax = fig.axes[0]
    hu, hl = ax.lines[0].get_xydata(), ax.lines[1].get_xydata()
    np.testing.assert_allclose(hu[:, 1], kick_model.kick_timing_curve(hu[:, 0], "HU", L), rtol=1e-13)
    np.testing.assert_allclose(hl[:, 1], kick_model.kick_timing_curve(hl[:, 0], "HL", L), rtol=1e-13)
    # Paper: max E_5 = 0.0885 l^2 at T_3 / 2; tolerance 2e-3 for its unrounded segment data (docs/conventions.md).
    assert hu[:, 1].max() / L**2 == pytest.approx(0.0885, rel=2e-3)
    tmax, emax = kick_model.kick_timing_maximum("HU", L)
    assert hu[:, 1].max() == pytest.approx(emax, rel=1e-14)
    np.testing.assert_allclose(ax.lines[4].get_xydata(), [[tmax, emax]], rtol=1e-14)
    assert ax.lines[2].get_ydata()[0] == pytest.approx(kick_model.wobbling_threshold("HU", L), rel=1e-14)
    # the shaded wobbling region reaches up to l^2 / (2 I_s,y)
    Isy = divecore.Body.frohlich().inertia(math.pi, math.pi)[1, 1]
    span = ax.patches[0]
    top = span.get_patch_transform().transform(span.get_path().vertices)[:, 1].max()
    assert top == pytest.approx(L**2 / (2 * Isy), rel=1e-9)
    assert hu[:, 1].min() < top  # the HU curve enters the wobbling region near tau_3 = 0 mod T_3
    # scaling: energies go as l^2
    other = kick_figures.E5tk(l=137.0, kicks="HU").axes[0].lines[0].get_ydata()
    assert other.max() / 137.0**2 == pytest.approx(hu[:, 1].max() / L**2, rel=1e-12)


def test_E5slow_marks_the_maximum(dive):
    ax = dive_figures.E5slow(dive, samples=121).axes[0]
    curve = ax.lines[0].get_xydata()
    assert curve[0, 0] == 0.0 and curve[-1, 0] == pytest.approx(dive.period3)
    np.testing.assert_allclose(ax.lines[2].get_xydata(), [[dive.tau3, dive.energy5]], rtol=1e-14)
    assert set(ax.lines[1].get_xdata()) == {dive.tau3}  # the dashed vertical line
    assert ax.lines[1].get_linestyle() == "--"
    k = int(np.argmax(curve[:, 1]))
    assert curve[k, 0] == dive.tau3  # the global maximum of the scan is the dive's tau_3 ...
    assert curve[k, 1] == pytest.approx(dive.energy5, rel=1e-8)  # ... and the dive's E_5
    picks = curve[::30]
    again = divecore.kick_timing_energies(dive.summaries[2].start, "DU", picks[:, 0], "HL", 0.25)
    np.testing.assert_allclose(picks[:, 1], again, rtol=1e-12)


def test_E7slow_marks_the_minimum(dive):
    ax = dive_figures.E7slow(dive, samples=121).axes[0]
    curve = ax.lines[0].get_xydata()
    frac = dive.tau5 - dive.whole_periods5 * dive.period5
    (x, y), = ax.lines[2].get_xydata()
    assert x == pytest.approx(frac, rel=1e-14)
    assert set(ax.lines[1].get_xdata()) == {x}
    assert y == pytest.approx(curve[:, 1].min(), rel=1e-8)
    assert curve[np.argmin(curve[:, 1]), 0] == x
    # the tangency E_7(tau_5) = E_3 at the minimum (docs/conventions.md)
    assert y == pytest.approx(dive.energy3, rel=1e-6)
    assert ax.lines[3].get_ydata()[0] == dive.energy3


def test_Lqfullcurve_is_the_trajectory(dive):
    fig = dive_figures.Lqfullcurve(dive, samples=700)
    axL, axq = fig.axes[:2]
    path = divecore.trajectory(dive.stages, samples=700)
    for i in range(3):
        np.testing.assert_array_equal(axL.lines[i].get_xydata(), np.column_stack([path.t, path.L[:, i]]))
    for i in range(4):
        np.testing.assert_array_equal(axq.lines[i].get_xydata(), np.column_stack([path.t, path.q[:, i]]))
    bounds = np.cumsum([s.duration for s in dive.stages])[:-1]
    dashed = sorted(ln.get_xdata()[0] for ln in axL.lines[3:])
    np.testing.assert_allclose(dashed, bounds, rtol=1e-14)


def test_Lsphereall_mercator_and_area(dive):
    fig = dive_figures.Lsphereall(dive, samples=4000)
    ax3, ax = fig.axes[0], fig.axes[1]
    lon, lat = ax.lines[0].get_xdata(), ax.lines[0].get_ydata()
    x, y, z = ax3.lines[0].get_data_3d()
    np.testing.assert_allclose(np.sqrt(x**2 + y**2 + z**2), dive.l, rtol=1e-7)  # on the L-sphere
    # the longitude is the integrator's running winding: the unwrapped atan2(L_y, L_x) of the drawn points
    elon, elat = sphere.mercator(np.column_stack([x, y, z]))
    np.testing.assert_allclose(lon, elon, rtol=0, atol=1e-8)  # the winding is integrated (rtol 1e-10)
    np.testing.assert_array_equal(lat, elat)
    assert np.all(np.abs(np.diff(lon)) < math.pi)  # the mod 2 pi is removed
    # the dive starts and ends in pure somersault, (0, l, 0): longitude pi/2, and winds n times
    assert lon[0] == pytest.approx(math.pi / 2) and lat[0] == pytest.approx(0.0, abs=1e-12)
    assert (lon[-1] - lon[0]) / (2 * math.pi) == pytest.approx(dive.twists, abs=1e-6)
    # the shaded area is the dive's A = -l int L_z dlon (docs/conventions.md) -- the sign convention: A > 0 here
    A = -np.trapezoid(dive.l**2 * np.sin(lat), lon) if hasattr(np, "trapezoid") else \
        -np.trapz(dive.l**2 * np.sin(lat), lon)
    assert abs(A) == pytest.approx(dive.total_area, rel=1e-4)
    # boundary points sit on the curve at the stage boundaries
    path = divecore.trajectory(dive.stages, np.concatenate([[0.0], np.cumsum([s.duration for s in dive.stages])]))
    blon, blat = ax.lines[1].get_xdata(), ax.lines[1].get_ydata()
    np.testing.assert_allclose(blat, sphere.mercator(path.L)[1], atol=1e-9)
    assert len(blon) == len(dive.stages) + 1 and set(blon) <= set(lon)


def test_areas_bars(dive):
    fig = dive_figures.areas(dive, samples=1000)
    bars = [p.get_height() for p in fig.axes[0].patches]
    np.testing.assert_allclose(bars, [dive.areas[f"A{k}"] for k in range(2, 9)], rtol=1e-14)


def test_sphereY_separatrices_and_orbits():
    body = divecore.Body.frohlich()
    I = body.inertia(math.pi, math.pi)
    _, J = body.principal(math.pi, math.pi)
    ax = rigid_figures.sphereY(l=L, twisting=2, wobbling=2, samples=200).axes[0]
    Iinv = np.linalg.inv(I)

    def energy(P):
        return 0.5 * np.einsum("ni,ij,nj->n", P, Iinv, P)

    lines = [np.column_stack(ln.get_data_3d()) for ln in ax.lines]
    for P in lines[:4]:  # the separatrices: on the sphere, at 2E = l^2 / J_y, from pole to pole
        np.testing.assert_allclose(np.linalg.norm(P, axis=1), L, rtol=1e-13)
        np.testing.assert_allclose(energy(P), L**2 / (2 * J[1]), rtol=1e-12)
        np.testing.assert_allclose(np.abs(P[[0, -1], 1]), L, rtol=1e-12)
    sep = L**2 / (2 * J[1])
    for P in lines[4:6]:
        E = energy(P)
        assert np.ptp(E) < 1e-9 * E[0] and E[0] > sep  # twisting orbits
    for P in lines[6:8]:
        E = energy(P)
        assert np.ptp(E) < 1e-9 * E[0] and E[0] < sep  # wobbling orbits


def test_rigidorbit_and_L3kick():
    body = divecore.Body.frohlich()
    X = -body.tilt("LU")
    P = np.column_stack(rigid_figures.rigidorbit(l=L, samples=200).axes[0].lines[0].get_data_3d())
    orbit = divecore.RigidOrbit(body.inertia(0.0, math.pi), divecore.rotation_x(-X) @ [0.0, L, 0.0])
    np.testing.assert_allclose(P, orbit(np.linspace(0.0, orbit.period, 200)), rtol=1e-13, atol=1e-12)
    fig = kick_figures.L3kick(l=L, samples=200)
    F = np.column_stack(fig.axes[0].lines[1].get_data_3d())
    np.testing.assert_allclose(F, P @ divecore.rotation_x(X).T, atol=1e-12)
    # the HU family's energies in UU are fig:E5tk's curve
    E = 0.5 * np.einsum("ni,ij,nj->n", F, np.linalg.inv(body.inertia(math.pi, math.pi)), F)
    np.testing.assert_allclose(E, kick_model.kick_timing_curve(np.linspace(0.0, orbit.period, 200), "HU", L),
                               rtol=1e-12)


@pytest.mark.parametrize("m, n", [(2.5, 3), (1.5, 8)])
def test_other_dives(m, n):
    d = divecore.build_dive(m, n, l=120.0, shape_time=0.2)
    ax = dive_figures.Lsphereall(d, samples=1500).axes[1]
    lon = ax.lines[0].get_xdata()
    assert (lon[-1] - lon[0]) / (2 * math.pi) == pytest.approx(n, abs=1e-6)
    ax = dive_figures.E5slow(somersaults=m, twists=n, l=120.0, shape_time=0.2, samples=61).axes[0]
    assert ax.lines[2].get_ydata()[0] == pytest.approx(d.energy5, rel=1e-12)


def test_five_stage_dive():
    d = divecore.build_dive(1.5, 1)
    assert d.mechanism == "five-stage"
    _assert_not_uniform(dive_figures.Lqfullcurve(d, samples=200))
    with pytest.raises(ValueError, match="9-stage"):
        dive_figures.E5slow(d)


def test_render_refuses_unknown_options(tmp_path):
    # Each figure ignores the options of the others (one set of dive options serves all), but an
    # option no figure takes is a mistake, not something to ignore.
    with pytest.raises(TypeError, match=r"unknown option\(s\) \['shapetime'\]"):
        plots.render("E5tk", tmp_path / "e5.png", shapetime=0.2)
    with pytest.raises(ValueError, match="figure 'E6' is not one of"):
        plots.render("E6", tmp_path / "e6.png")
