"""The vessel model: a hydrodynamic dataset with its actuators, above ``hydro`` and ``actuators``.

:mod:`ridecontrol.vessel.vessel` holds :class:`~ridecontrol.vessel.vessel.Vessel`, the vessel at
one speed :class:`~ridecontrol.vessel.vessel.VesselAtSpeed` (``Vessel.at(speed)``) and
``load_vessel``; :mod:`~ridecontrol.vessel.radiation` the fluid-memory fit,
:mod:`~ridecontrol.vessel.appendages` the fixed T-foils' lift and
:mod:`~ridecontrol.vessel.checks` the vessel-level check of a data file.
"""
