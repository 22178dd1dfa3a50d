"""The figures of notebook 12 (flexarm.study.figures): each draws exactly the data it is given
(relative frequencies start at 1, the limits sit where base_limits puts them, residuals in % and
mm) on the axes the notebook describes."""

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import pytest

import flexarm as fa
from flexarm.study import figures as pf
from flexarm.study import payload as pl
from flexarm.study import payload_tables as pt


@pytest.fixture(autouse=True)
def close_figures():
    yield
    plt.close("all")


def test_payload_frequency_figure_starts_at_one_and_falls():
    by_mass = pl.payload_frequencies(fa.paper_manipulator(), [0.0, 0.5, 1.0], nodes=9)
    band = pt.zv_band()
    ax = pf.payload_frequency_figure(by_mass, band, 9).axes[0]
    lines = ax.get_lines()
    assert [line.get_label() for line in lines] == [r"$\omega_1$", r"$\omega_2$"]
    for line in lines:
        y = line.get_ydata()
        assert y[0] == 1.0 and (np.diff(y) < 0).all()
    (span,) = ax.patches  # the ZV band, in omega / omega(no payload)
    assert np.allclose([span.get_y(), span.get_y() + span.get_height()], band)


def test_base_stiffness_figure_marks_the_limits():
    ks = np.array([10.0, 1e3, 1e6])
    hubs = {J: fa.paper_manipulator(hub_inertia=J) for J in (0.0, 1.0)}
    sweeps = {J: pl.stiffness_sweep(r, ks, nodes=9) for J, r in hubs.items()}
    limits = {J: pl.base_limits(r, nodes=9) for J, r in hubs.items()}
    ax = pf.base_stiffness_figure(ks, sweeps, limits, 9).axes[0]
    assert ax.get_xscale() == ax.get_yscale() == "log"
    lines = ax.get_lines()
    assert len(lines) == 2 * 2 + 2 + 1  # omega1, omega2 per J; a pinned limit per J; sqrt(k/J)
    flat = [line.get_ydata()[0] for line in lines if np.ptp(line.get_ydata()) == 0]
    assert np.allclose(sorted(flat), sorted(v["pinned"][0] for v in limits.values()))
    rigid = lines[-1].get_ydata()
    assert np.allclose(rigid, sweeps[0.0].rigid_oscillator_rad_s)
    assert (np.diff(lines[0].get_ydata()) > 0).all()  # omega1 rises with k
    (clamped,) = ax.collections
    ys = [seg[0, 1] for seg in clamped.get_segments()]
    assert np.allclose(ys, limits[0.0]["clamped"])


def test_shaper_and_residual_figures_plot_their_tables():
    m = np.array([0.0, 0.5, 1.0])
    table = pd.DataFrame(
        {
            "tip_mass_kg": m,
            "zv_relative": [0.0, 0.1, 0.2],
            "zv_closed_form": [0.0, 0.1, 0.21],
            "zvd_relative": [0.0, 0.01, 0.04],
            "zvd_closed_form": [0.0, 0.01, 0.04],
        }
    )
    designs = {"ZV at 0 kg": (table, "zv"), "ZVD at 0 kg": (table, "zvd")}
    ax = pf.shaper_payload_figure(designs, 1.0, 0.1).axes[0]
    lines = ax.get_lines()
    assert len(lines) == 2 * 2 + 1  # simulated and closed form per design, the 5 % level
    assert np.allclose(lines[0].get_ydata(), [0.0, 10.0, 20.0])  # in % of the unshaped
    assert lines[-1].get_ydata()[0] == 5
    assert "1 deg in 0.1 s" in ax.get_title()
    moves = pd.DataFrame({"tip_mass_kg": m, "unshaped": [1e-3, 2e-3, 3e-3], "ZV": [1e-4] * 3})
    ax = pf.residual_mm_figure(moves, 90.0, 1.0).axes[0]
    assert ax.get_yscale() == "log"
    assert [line.get_label() for line in ax.get_lines()] == ["unshaped", "ZV"]
    assert np.allclose(ax.get_lines()[0].get_ydata(), [1.0, 2.0, 3.0])  # mm


def test_a_design_keeps_its_colour_across_notebook_12s_figures():
    """fig12_shaper_payload and fig12_residual_mm sit side by side (issue 23): each design has
    one colour (its shaper) and one line style (its design payload) in both."""
    m = np.array([0.0, 1.0])
    table = pd.DataFrame({"tip_mass_kg": m, **{f"{s}_{c}": [0.1, 0.2] for s in ("zv", "zvd")
                          for c in ("relative", "closed_form")}})  # fmt: skip
    labels = ["ZV at 0 kg", "ZVD at 0 kg", "ZVD at 0.71 kg"]
    designs = {label: (table, label.split()[0].lower()) for label in labels}
    relative = pf.shaper_payload_figure(designs, 1.0, 0.1).axes[0]
    moves = pd.DataFrame(
        {"tip_mass_kg": m, "unshaped": [1e-3] * 2, **dict.fromkeys(labels, [1e-4] * 2)}
    )
    absolute = pf.residual_mm_figure(moves, 90.0, 1.0).axes[0]
    style = {}
    for ax in (relative, absolute):
        for line in ax.get_lines():
            if line.get_label() in labels:
                seen = (line.get_color(), line.get_linestyle())
                assert style.setdefault(line.get_label(), seen) == seen
    assert len(set(style.values())) == len(labels)  # and no two designs alike
