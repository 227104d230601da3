"""plots.mu: the μ figure carries one upper and one lower curve per μ test, the unit line and its labels."""

import numpy as np
import xarray as xr

from ridecontrol.io import save_figure
from ridecontrol.plots.mu import plot_mu

KEYS = ("rs", "np", "rp")


def mu_curves(rng) -> xr.Dataset:
    """Random positive upper bounds over 30 frequencies, lower bounds 90 % of them."""
    omega = np.logspace(-1, 1, 30)
    data = {}
    for key in KEYS:
        upper = rng.uniform(0.2, 1.5, omega.size)
        data[f"{key}_upper"], data[f"{key}_lower"] = ("omega", upper), ("omega", 0.9 * upper)
    return xr.Dataset(data, coords={"omega": omega})


def test_plot_mu_writes_a_png_with_every_bound_and_the_encounter_peak(rng, tmp_path):
    mu = mu_curves(rng)
    fig = plot_mu(mu, title="wpc86 at 41 kn", encounter_peak=1.3)
    path = tmp_path / "mu.png"
    save_figure(fig, path)
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    (ax,) = fig.axes
    assert ax.get_xscale() == "log" and ax.get_ylabel() == "μ" and ax.get_title() == "wpc86 at 41 kn"
    assert ax.get_xlabel() == "encounter frequency ω [rad/s]"
    curves = {line.get_label(): line for line in ax.get_lines() if not line.get_label().startswith("_")}
    # Six bound curves (solid upper, dashed lower), each labelled with its peak; the encounter peak line.
    for key in KEYS:
        upper = [c for label, c in curves.items() if label.endswith(f"upper {mu[f'{key}_upper'].max():.3f}")]
        lower = [c for label, c in curves.items() if label == f"lower {mu[f'{key}_lower'].max():.3f}"]
        assert len(upper) == 1 and len(lower) == 1
        np.testing.assert_array_equal(upper[0].get_ydata(), mu[f"{key}_upper"].values)
        assert upper[0].get_linestyle() == "-" and lower[0].get_linestyle() == "--"
    assert "encounter peak 1.30 rad/s" in curves
    # The unit line μ = 1 (the guarantee's threshold) is drawn.
    assert any(np.all(np.asarray(line.get_ydata()) == 1.0) for line in ax.get_lines())
    assert {t.get_text() for t in ax.get_legend().get_texts()} == set(curves)
