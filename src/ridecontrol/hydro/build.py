"""Build the shipped ``wpc86`` hydrodynamic dataset: mesh → zero-speed BEM → STF → file.

The full build (0.6 m panels, 40 wave frequencies, six speeds) is what
``src/ridecontrol/data/wpc86.nc`` contains; the coarse build (2 m panels,
8 frequencies, two speeds) exists for tests and takes a few seconds.
"""

from __future__ import annotations

import time
from dataclasses import asdict, dataclass, field

import numpy as np
import xarray as xr

from ..constants import GRAVITY, RHO_SEAWATER
from ..errors import require_range
from ..model.dofs import DOFS
from ..model.particulars import WPC86, WPC86_ACTUATORS, WPC86_SPEEDS_MS, ActuatorLayout, VesselParticulars
from ..waves.encounter import encounter_frequency
from .bem import HEAD_SEAS, solve_zero_speed
from .dataset import make_hydro_dataset, validate_hydro_dataset
from .forward_speed import stf_diffraction, stf_excitation, stf_radiation
from .mesh import catamaran_body, isolated_demihull_body, mesh_valid_omega
from .optional import import_capytaine


def wave_frequency_grid(low: float = 0.15, high: float = 2.2, n: int = 40) -> np.ndarray:
    """Wave frequencies for head seas, denser where sea states 3–7 and the RAO peaks lie.

    Half of the points go to [0.35, 1.2] rad/s, which holds the spectral peaks of
    modal periods 7.5–15 s (0.42–0.84 rad/s) and the wave frequencies whose
    encounter frequency meets the heave/pitch resonance at the paper's speeds.

    Parameters
    ----------
    low, high : float
        Range [rad/s].
    n : int
        Number of points (≥ 8).

    Returns
    -------
    ndarray
        Strictly increasing frequencies [rad/s].
    """
    require_range("n", n, 8, None)
    require_range("low", low, 0.0, None, low_inclusive=False, unit="rad/s")
    require_range("high", high, max(low, 1.2), None, low_inclusive=False, unit="rad/s")
    lo_band = max(low, 0.35)
    n_low = max(2, round(0.15 * n))
    n_mid = max(3, round(0.5 * n))
    n_high = max(2, n - n_low - n_mid)
    parts = [np.linspace(low, lo_band, n_low, endpoint=False),
             np.linspace(lo_band, 1.2, n_mid, endpoint=False),
             np.linspace(1.2, high, n_high)]
    return np.unique(np.concatenate(parts))


@dataclass(frozen=True)
class BuildSettings:
    """What a hydrodynamic build computes.

    Parameters
    ----------
    panel_size : float
        Target hull panel size [m].
    omega : tuple of float
        Wave frequencies [rad/s].
    speeds : tuple of float
        Forward speeds [m/s].
    n_high_frequency : int
        Extra radiation frequencies between the top wave frequency and the mesh limit.
    lid : bool
        Use a waterplane lid (irregular-frequency removal).
    hull_interaction : bool
        Solve both hulls together (zero-speed hydrodynamic interaction included);
        False (default) sums two isolated demihulls, see ``docs/hydrodynamics.md``.
    """

    panel_size: float = 0.6
    omega: tuple[float, ...] = field(default_factory=lambda: tuple(wave_frequency_grid()))
    speeds: tuple[float, ...] = WPC86_SPEEDS_MS
    n_high_frequency: int = 10
    lid: bool = True
    hull_interaction: bool = False

    @classmethod
    def coarse(cls) -> "BuildSettings":
        """Coarse settings for tests: 2 m panels, 8 frequencies, speeds 0 and 21.093 m/s."""
        return cls(panel_size=2.0, omega=tuple(wave_frequency_grid(0.2, 2.0, 8)),
                   speeds=(0.0, WPC86_SPEEDS_MS[-1]), n_high_frequency=2)


def radiation_frequency_grid(wave_omega: np.ndarray, valid_omega: float, n_high: int) -> np.ndarray:
    """Zero-speed radiation frequencies: the wave grid up to the mesh limit, then n_high more up to it.

    Parameters
    ----------
    wave_omega : array_like
        Wave frequencies [rad/s].
    valid_omega : float
        Highest frequency the mesh resolves [rad/s].
    n_high : int
        Extra frequencies between the top wave frequency below the limit and the limit.

    Returns
    -------
    ndarray
        Strictly increasing radiation frequencies [rad/s].
    """
    w = np.asarray(wave_omega, dtype=float)
    below = w[w < valid_omega]
    start = below[-1] if below.size else valid_omega
    extra = np.linspace(start, valid_omega, n_high + 1)[1:] if n_high > 0 and start < valid_omega else []
    return np.unique(np.concatenate([below, extra]))


def _kj_matrix(da) -> np.ndarray:
    """A Capytaine (influenced_dof, radiating_dof) DataArray as a [k, j] array in (Heave, Pitch) order."""
    dofs = list(DOFS)
    return np.asarray(da.sel(influenced_dof=dofs, radiating_dof=dofs).transpose("influenced_dof", "radiating_dof").values)


def _haskind_check(radiation, waves, wave_omega: np.ndarray, rho: float) -> float:
    """Largest |F_D(Haskind) − F_D(direct)| / |F_D(direct)| at U = 0 over frequencies with a resolved mesh."""
    resolved = wave_omega <= radiation.omega[-1]
    haskind = waves.scale * stf_diffraction(radiation.potentials_at(wave_omega), waves.incident_normal_velocity,
                                            waves.face_areas, wave_omega, rho)
    err = np.abs(haskind - waves.diffraction) / np.maximum(np.abs(waves.diffraction).max(axis=0), 1e-300)
    return float(np.max(err[resolved])) if np.any(resolved) else float("nan")


def _forward_speed_coefficients(radiation, waves, wave_omega: np.ndarray, speeds: np.ndarray, rho: float,
                                g: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """STF added mass, damping (stored [speed, ω, j, k]) and excitation [speed, ω, k] at every speed."""
    added, damping, forces = [], [], []
    for u in speeds:
        we = encounter_frequency(wave_omega, u, g)
        a0, b0 = radiation.at(we)
        a, b = stf_radiation(a0, b0, we, u)
        added.append(a.transpose(0, 2, 1))  # [k, j] -> stored [radiating j, influenced k]
        damping.append(b.transpose(0, 2, 1))
        diffraction = waves.scale * stf_diffraction(radiation.potentials_at(we), waves.incident_normal_velocity,
                                                    waves.face_areas, wave_omega, rho)
        forces.append(stf_excitation(waves.froude_krylov, diffraction, we, u))
    return np.stack(added), np.stack(damping), np.stack(forces)


def _particulars_attrs(particulars: VesselParticulars, actuators: ActuatorLayout) -> dict:
    """Particulars under their own field names (``name``, ``lwl``, ``lcg_from_transom``, ...) and the actuators."""
    attrs = dict(asdict(particulars))
    attrs.update(asdict(actuators))
    attrs["z_cg"] = particulars.z_cg
    attrs["pitch_inertia"] = particulars.pitch_inertia
    return attrs


def build_hydro_dataset(settings: BuildSettings | None = None, *,
                        particulars: VesselParticulars = WPC86, actuators: ActuatorLayout = WPC86_ACTUATORS,
                        rho: float = RHO_SEAWATER, g: float = GRAVITY, progress_bar: bool = True,
                        command: str = "ridecontrol hydro build") -> xr.Dataset:
    """Compute the hydrodynamic dataset of a catamaran from its particulars.

    Parameters
    ----------
    settings : BuildSettings, optional
        Mesh and grids (default: the full shipped build).
    particulars : VesselParticulars
        Vessel (default ``wpc86``).
    actuators : ActuatorLayout
        Actuator positions stored in the attributes.
    rho, g : float
        Water density [kg/m³] and gravity [m/s²].
    progress_bar : bool
        Show Capytaine's progress bar.
    command : str
        Recorded in the ``history`` attribute.

    Returns
    -------
    xarray.Dataset
        Validated dataset of the schema in ``docs/conventions.md``.
    """
    s = settings or BuildSettings()
    start = time.perf_counter()
    model = catamaran_body(particulars, s.panel_size, lid=s.lid, rho=rho, g=g)
    body = model.body
    wave_omega = np.asarray(s.omega, dtype=float)
    speeds = np.asarray(s.speeds, dtype=float)
    solved = body if s.hull_interaction else isolated_demihull_body(model, lid=s.lid)
    valid = mesh_valid_omega(solved)
    rad_omega = radiation_frequency_grid(wave_omega, valid, s.n_high_frequency)
    radiation, waves = solve_zero_speed(solved, rad_omega, wave_omega, rho=rho, g=g, progress_bar=progress_bar)
    if not s.hull_interaction:
        radiation, waves = radiation.scaled(2.0), waves.scaled(2.0)  # two isolated demihulls
    added, damping, forces = _forward_speed_coefficients(radiation, waves, wave_omega, speeds, rho, g)
    inertia = _kj_matrix(body.inertia_matrix)
    stiffness = _kj_matrix(body.hydrostatic_stiffness)
    cpt = import_capytaine("building hydrodynamic data with the BEM")

    elapsed = time.perf_counter() - start
    attrs = _particulars_attrs(particulars, actuators)
    attrs.update({f"form_{k}": v for k, v in asdict(model.form).items()})
    attrs.update({
        "mesh_panel_size": s.panel_size,
        "hull_interaction": int(s.hull_interaction),
        "mesh_hull_panels": int(body.mesh.nb_faces),
        "mesh_lid_panels": int(body.lid_mesh.nb_faces) if body.lid_mesh is not None else 0,
        "mesh_displacement_kg": float(body.mass),
        "mesh_lcb_x": float(model.centre_of_buoyancy[0]),
        "bem_valid_omega": float(valid),
        "bem_high_frequency_blend": "A = Ainf + (A(w_v) - Ainf)(w_v/w)^2, B = B(w_v)(w_v/w)^2 above w_v",
        "forward_speed_method": "Salvesen-Tuck-Faltinsen (1970) corrections of zero-speed 3-D BEM coefficients",
        "excitation_method": "Froude-Krylov at the wave frequency + STF diffraction: Haskind integral of the "
                             "incident wave (w) with the radiation potential at w_e, pitch + U/(i w_e) F3_diffraction",
        "haskind_check_u0": _haskind_check(radiation, waves, wave_omega, rho),
        "source": f"ridecontrol.hydro.build with Capytaine {cpt.__version__}",
        "history": f"{time.strftime('%Y-%m-%dT%H:%M:%SZ', time.gmtime())} {command} "
                   f"({elapsed:.0f} s, {len(rad_omega) + 1} radiation and {len(wave_omega)} diffraction frequencies)",
        "build_seconds": float(elapsed),
    })
    ds = make_hydro_dataset(speeds, wave_omega, added, damping, forces, inertia, stiffness, attrs, rho=rho, g=g)
    ds.attrs["wave_direction"] = HEAD_SEAS
    return validate_hydro_dataset(ds)
