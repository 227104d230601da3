"""Hydrodynamic data: the data-file schema and its I/O, the wpc86 hull and its BEM build.

The functions a vessel model needs are re-exported here from :mod:`.dataset`; the
BEM build (:mod:`ridecontrol.hydro.build`) imports Capytaine only when it is used,
and the importers (:mod:`.mss_import`, :mod:`.capytaine_import`), the hull file
(:mod:`.hull_file`) and the physical checks (:mod:`.physics`) are imported from
their modules. The encounter frequency is :func:`ridecontrol.waves.encounter_frequency`.

load_hydro_dataset, save_hydro_dataset
    Read and write a hydrodynamic data file (NetCDF).
validate_hydro_dataset
    Check a dataset against the schema.
radiation_coefficients, excitation
    Added mass and damping, and the wave excitation, interpolated at a speed.
wpc86_data_path
    The path of the shipped wpc86 dataset.
"""

from .dataset import (
    excitation,
    load_hydro_dataset,
    radiation_coefficients,
    save_hydro_dataset,
    validate_hydro_dataset,
    wpc86_data_path,
)

__all__ = [
    "excitation",
    "load_hydro_dataset",
    "radiation_coefficients",
    "save_hydro_dataset",
    "validate_hydro_dataset",
    "wpc86_data_path",
]
