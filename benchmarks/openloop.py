"""Benchmark: one-hour full-scale open-loop run at 100 Hz (issue 9 target: ≤ 1 s with the fluid-memory plant).

Usage::

    .venv/bin/python benchmarks/openloop.py [--vessel wpc86] [--repeat 3]

Prints the wall time of each stage (wave synthesis, integration, statistics)
and of the whole :func:`simulate_open_loop` call for the fluid-memory
(``memory``) and the constant-coefficient (``constant``) plant, best of
``--repeat`` runs (the nominal radiation fit is cached, so it is not in the
time); then the accuracy figures: one-hour RMS heave, pitch and bow vertical
acceleration of each plant against the frequency-domain prediction of the same
model (frequency-dependent A(ω), B(ω) for ``memory``, the frozen coefficients
for ``constant``; the same foil force law in both), and the record's Hs, at
SSN 3–6 and 28.1 and 41 kn (seed 11, as in ``tests/unit/simulation/test_wpc86_openloop.py``).
"""

from __future__ import annotations

import argparse
import time

import math

from ridecontrol.metrics.summary import motion_statistics
from ridecontrol.simulation.frequency_domain import predicted_rms
from ridecontrol.simulation.openloop import simulate_open_loop
from ridecontrol.simulation.scenario import Scenario, design_coefficients, wave_forcing
from ridecontrol.vessel.vessel import load_vessel
from ridecontrol.waves import nato_sea_state


def best_time(func, repeat: int) -> float:
    """Best wall time of ``repeat`` calls [s]."""
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        func()
        times.append(time.perf_counter() - t0)
    return min(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--vessel", default="wpc86")
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    vessel = load_vessel(args.vessel)
    scenario = Scenario(nato_sea_state(5), speed=21.093 if vessel.speed_range[1] >= 21.093 else vessel.speed_range[1],
                        duration=3600.0, seed=1, dt=0.01)
    coeffs = design_coefficients(vessel.at(scenario.speed), scenario)
    t_waves = best_time(lambda: wave_forcing(vessel.at(scenario.speed), scenario), args.repeat)
    simulate_open_loop(vessel.at(scenario.speed), scenario, coeffs)  # fills the radiation-fit cache
    print(f"vessel {vessel.name}, SSN 5, {scenario.speed:.3f} m/s, 3600 s at dt = 0.01 s "
          f"({scenario.n_samples} steps), best of {args.repeat}")
    print(f"  wave synthesis (elevation + force): {t_waves:7.3f} s")
    for plant, target in (("memory", 1.0), ("constant", 5.0)):
        t_sim = best_time(lambda: simulate_open_loop(vessel.at(scenario.speed), scenario, coeffs, plant=plant),
                          args.repeat)
        print(f"  simulate_open_loop, {plant:8s} plant: {t_sim:7.3f} s   target <= {target:g} s: "
              f"{'PASS' if t_sim <= target else 'FAIL'}")
    result = simulate_open_loop(vessel.at(scenario.speed), scenario, coeffs)
    t_stats = best_time(lambda: motion_statistics(result), args.repeat)
    print(f"  motion statistics + MSI:            {t_stats:7.3f} s")
    print_accuracy(vessel)


def print_accuracy(vessel) -> None:
    """Simulated vs frequency-domain RMS and the record's Hs, one line per plant, sea state and speed."""
    print("one-hour records, dt 0.01 s, seed 11: simulated vs RAO x spectrum of the same model (target: within 3 %)")
    worst = {"memory": 0.0, "constant": 0.0}
    for plant in ("memory", "constant"):
        for number in (3, 4, 5, 6):
            for speed in (14.475, 21.093):
                sea = nato_sea_state(number)
                scenario = Scenario(sea, speed, duration=3600.0, seed=11, dt=0.01)
                coeffs = design_coefficients(vessel.at(scenario.speed), scenario)
                ds = simulate_open_loop(vessel.at(scenario.speed), scenario, coeffs, plant=plant)
                stats = motion_statistics(ds)
                pred = predicted_rms(vessel.at(speed), scenario.wave_spectrum(),
                                     coeffs if plant == "constant" else None)
                got = {q: float(stats["value"].sel(quantity=q, statistic="rms"))
                       for q in ("heave", "pitch", "vertical_acceleration_bow")}
                err = {q: 100 * (got[q] / pred[q] - 1) for q in got}
                worst[plant] = max(worst[plant], *(abs(e) for e in err.values()))
                hs = 4.0 * float(ds["wave_elevation"].std())
                print(f"  {plant:8s} SSN {number}, {speed:6.3f} m/s: heave {got['heave']:.4f} m ({err['heave']:+.2f} %), "
                      f"pitch {math.degrees(got['pitch']):.4f} deg ({err['pitch']:+.2f} %), "
                      f"bow acc. {got['vertical_acceleration_bow']:.3f} m/s² ({err['vertical_acceleration_bow']:+.2f} %), "
                      f"Hs {hs:.3f} m ({100 * (hs / sea.hs - 1):+.2f} %)")
    for plant, w in worst.items():
        print(f"  worst |error| {plant}: {w:.2f} % ({'PASS' if w <= 3 else 'FAIL'})")
    pred = predicted_rms(vessel.at(21.093), Scenario(nato_sea_state(6), 21.093).wave_spectrum())
    bow = pred["vertical_acceleration_bow"]
    print(f"SSN 6, 41 kn, uncontrolled RMS bow vertical acceleration (frequency-dependent): {bow:.2f} m/s² = "
          f"{bow / 9.81:.3f} g (target < 0.7 g: {'PASS' if bow < 0.7 * 9.81 else 'FAIL'})")


if __name__ == "__main__":
    main()
