"""Validation case: heave added mass and damping of a floating hemisphere in deep water.

Reference: A. Hulme, "The wave forces acting on a floating hemisphere undergoing
forced periodic oscillations", J. Fluid Mech. 121 (1982) 443–463, Table 1
(heave), non-dimensionalised as

    μ = A33 / (ρ ⅔ π R³),      λ = B33 / (ρ ⅔ π R³ ω),

against the deep-water wavenumber K R = ω² R / g.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import require_range
from .optional import import_capytaine

__all__ = ["HULME_1982_HEAVE", "HemisphereHeave", "hemisphere_body", "hemisphere_heave"]

HULME_1982_HEAVE: dict[float, tuple[float, float]] = {
    0.2: (0.7938, 0.2793),
    0.5: (0.5861, 0.3391),
    1.0: (0.4284, 0.2484),
    1.6: (0.3871, 0.1469),
    2.0: (0.3884, 0.1031),
}
"""K R → (μ, λ) for a heaving hemisphere, Hulme (1982) Table 1."""


@dataclass(frozen=True)
class HemisphereHeave:
    """Computed and reference non-dimensional heave coefficients at one K R.

    Parameters
    ----------
    kr : float
        K R = ω² R/g.
    added_mass, damping : float
        Computed μ and λ.
    added_mass_reference, damping_reference : float
        Hulme's μ and λ.
    """

    kr: float
    added_mass: float
    damping: float
    added_mass_reference: float
    damping_reference: float

    @property
    def added_mass_error(self) -> float:
        """Relative error of μ."""
        return self.added_mass / self.added_mass_reference - 1.0

    @property
    def damping_error(self) -> float:
        """Relative error of λ."""
        return self.damping / self.damping_reference - 1.0


def hemisphere_body(radius: float = 1.0, resolution: tuple[int, int] = (24, 48), lid: bool = True):
    """Floating hemisphere (centre on the free surface) with a Heave dof.

    Parameters
    ----------
    radius : float
        R [m].
    resolution : tuple of int
        (n_theta, n_phi) of Capytaine's sphere mesh before clipping at z = 0.
    lid : bool
        Add a waterplane lid (irregular-frequency removal).

    Returns
    -------
    capytaine.FloatingBody
    """
    cpt = import_capytaine("the hemisphere BEM check")

    require_range("radius", radius, 0.0, None, low_inclusive=False, unit="m")
    mesh = cpt.mesh_sphere(radius=radius, center=(0.0, 0.0, 0.0), resolution=resolution).immersed_part()
    lid_mesh = mesh.generate_lid(z=0.0) if lid else None
    return cpt.FloatingBody(mesh=mesh, lid_mesh=lid_mesh,
                            dofs=cpt.rigid_body_dofs(only=["Heave"]), name="hemisphere")


def hemisphere_heave(kr_values: tuple[float, ...] = (0.5, 1.0, 2.0), radius: float = 1.0,
                     resolution: tuple[int, int] = (24, 48), lid: bool = True, rho: float = 1000.0,
                     g: float = 9.81) -> list[HemisphereHeave]:
    """Solve the heave radiation problem of a hemisphere at Hulme's K R values.

    Parameters
    ----------
    kr_values : tuple of float
        Keys of :data:`HULME_1982_HEAVE`.
    radius : float
        R [m].
    resolution : tuple of int
        Mesh resolution, see :func:`hemisphere_body`.
    lid : bool
        Use a lid.
    rho, g : float
        Density and gravity (the result is non-dimensional).

    Returns
    -------
    list of HemisphereHeave
    """
    cpt = import_capytaine("the hemisphere BEM check")

    body = hemisphere_body(radius, resolution, lid)
    solver = cpt.BEMSolver()
    scale = rho * 2.0 / 3.0 * np.pi * radius**3
    out = []
    for kr in kr_values:
        mu_ref, lam_ref = HULME_1982_HEAVE[kr]
        omega = float(np.sqrt(kr * g / radius))
        problem = cpt.RadiationProblem(body=body, radiating_dof="Heave", omega=omega, rho=rho, g=g)
        result = solver.solve(problem, keep_details=False)
        out.append(HemisphereHeave(kr=kr, added_mass=result.added_mass["Heave"] / scale,
                                   damping=result.radiation_damping["Heave"] / (scale * omega),
                                   added_mass_reference=mu_ref, damping_reference=lam_ref))
    return out
