"""Motion statistics, motion sickness incidence, run summaries and the tables they are printed in."""
