"""Time-domain simulation of the vessel, open and closed loop, and the frequency-domain prediction (docs/simulation.md)."""
