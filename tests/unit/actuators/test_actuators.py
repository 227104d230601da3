"""Tests of the actuator models: lift tables, eq. 3 forces, driving energy, servo, §3 check."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from ridecontrol.actuators import (ActuatorLimits, ActuatorSet, HingeMomentModel, LiftCurve, Servo,
                                   pitch_stiffness_from_gml, stability_check, surface_energy)
from ridecontrol.actuators.lift import (thin_aerofoil_flap_effectiveness, tfoil_lift_curve,
                                        whicker_fehlner_slope)
from ridecontrol.constants import RHO_SEAWATER, knots_to_ms
from ridecontrol.errors import InputError

DEG = math.pi / 180
ACT = ActuatorSet.default()


def hand_tfoil_cl(alpha_e: float) -> float:
    """C_L of the default T-foil written out by hand (attached flow).

    a0 = 0.105/deg = 6.0161/rad (NACA 2412), AR = 4.69²/8.8, Whicker–Fehlner slope
    a = a0·AR/(1.8 + sqrt(AR² + 4)), cross-flow k = 0.8/AR, α0 = −2.2°.
    """
    ar = 4.69**2 / 8.8
    a0 = 0.105 * 180 / math.pi
    a = a0 * ar / (1.8 + math.sqrt(ar * ar + 4))
    r = alpha_e + 2.2 * DEG
    return a * r + 0.8 / ar * r * abs(r)


# ---------------------------------------------------------------- eq. 3 forces
@settings(max_examples=40, deadline=None)
@given(fin=st.floats(-15, 15), flap=st.floats(-15, 15), tab=st.floats(0, 15))
def test_force_moment_matches_hand_calculation_of_eq3(fin, flap, tab):
    """F = Σ ½ρU²·A·C_L, M = −x·F (paper eq. 3, SPEC §2) by hand for attached flow.

    Hand values: both T-foils 2·½·1025·U²·8.8·C_L(fin + τ·flap) with the formula above,
    both tabs 2·½·1025·U²·(4.8·1.1)·0.046·tab[deg] (Savitsky–Brown), x_T = 32 m,
    x_F = −39 m, U = 41 kn. Tolerance 1e-5 relative to the force scale: the table is
    a 0.25° linear interpolation of the quadratic cross-flow term (error ≤ k·h²/4 ≈ 2e-6).
    """
    tau = 1 - (2 * math.pi / 3 - math.sin(2 * math.pi / 3)) / math.pi  # 25 % flap
    alpha_e = (fin + tau * flap) * DEG
    if not -22 * DEG < alpha_e < 23.9 * DEG:  # stay in attached flow for the hand formula
        return
    u = knots_to_ms(41.0)
    q = 0.5 * 1025.0 * u * u
    ft = 2 * q * 8.8 * hand_tfoil_cl(alpha_e)
    ff = 2 * q * 4.8 * 1.1 * 0.046 * tab
    f, m = ACT.force_moment((fin * DEG, flap * DEG, tab * DEG))
    scale = 2 * q * 8.8
    assert f == pytest.approx(ft + ff, abs=1e-5 * scale)
    assert m == pytest.approx(-32.0 * ft + 39.0 * ff, abs=1e-5 * scale * 39)


def test_force_moment_known_case_numbers():
    """One case worked out on paper: fin 5°, flap 0°, tab 10° at 41 kn.

    q = ½·1025·21.0922² = 228 002 Pa; α−α0 = 7.2° = 0.125664 rad; a = 3.00676/rad;
    C_L = 3.00676·0.125664 + 0.320057·0.125664² = 0.382896; F_T = 2·q·8.8·C_L = 1.53650 MN;
    F_F = 2·q·5.28·0.46 = 1.10754 MN; F = 2.64404 MN; M = −32·F_T + 39·F_F = −5.9739 MN·m.
    Tolerance 1e-5 relative on F (hand numbers carry 6 digits), 1e-4 on M (a difference).
    """
    f, m = ACT.force_moment((5 * DEG, 0.0, 10 * DEG))
    assert f == pytest.approx(2.64404e6, rel=1e-5)
    assert m == pytest.approx(-5.9739e6, rel=1e-4)


def test_force_moment_vectorised_equals_scalar():
    """The (..., 3) array path gives the same numbers as the scalar path (exact identity)."""
    rng = np.random.default_rng(3)
    angles = rng.uniform(ACT.limits.lower, ACT.limits.upper, size=(4, 5, 3))
    fm = ACT.force_moment(angles)
    assert fm.shape == (4, 5, 2)
    for idx in np.ndindex(4, 5):
        assert tuple(fm[idx]) == pytest.approx(ACT.force_moment(tuple(angles[idx])), rel=1e-14)


def test_froude_scaling_of_forces():
    """At model scale λ = 22 and the Froude speed, forces are full scale ÷ λ³ and moments ÷ λ⁴ (identity)."""
    model = ActuatorSet.default(scale=22.0)
    assert model.speed == pytest.approx(ACT.speed / math.sqrt(22.0))
    ang = (4 * DEG, -3 * DEG, 6 * DEG)
    fm_full, fm_model = ACT.force_moment(ang), model.force_moment(ang)
    assert fm_model[0] == pytest.approx(fm_full[0] / 22**3, rel=1e-12)
    assert fm_model[1] == pytest.approx(fm_full[1] / 22**4, rel=1e-12)
    assert model.limits.rate[0] == pytest.approx(13.5 * DEG * math.sqrt(22.0))


# ---------------------------------------------------------------- lift tables
def test_flap_effectiveness_thin_aerofoil_values():
    """τ = 1 − (θ − sinθ)/π: τ(1) = 1 (all-moving), τ(0.5) = 1 − (π/2 − 1)/π = 0.8183, τ(0.25) = 0.6090."""
    assert thin_aerofoil_flap_effectiveness(1.0) == pytest.approx(1.0, abs=1e-15)
    assert thin_aerofoil_flap_effectiveness(0.5) == pytest.approx(1 - (math.pi / 2 - 1) / math.pi, rel=1e-12)
    assert thin_aerofoil_flap_effectiveness(0.25) == pytest.approx(0.6090, abs=1e-4)


def test_whicker_fehlner_limits():
    """Lift slope → section slope for A → ∞ (within 1e-3 at A = 1e4) and is lower for small A."""
    a0 = 2 * math.pi
    assert whicker_fehlner_slope(a0, 1e4) == pytest.approx(a0, rel=1e-3)
    assert whicker_fehlner_slope(a0, 2.5) < 0.55 * a0
    with pytest.raises(InputError, match="aspect_ratio"):
        whicker_fehlner_slope(a0, 0.0)


def test_default_tfoil_curve_has_stall_within_range():
    """The default curve peaks at 0.9·1.6 = 1.44 and bottoms at 0.9·(−1.2) = −1.08 (SPEC §5 stall), to 1e-12.

    Zero lift at α0 = −2.2° to 1e-6 (α0 is between 0.25° knots; interpolating the quadratic
    cross-flow term there errs by ≈ 6e-7).
    """
    curve = tfoil_lift_curve(4.69**2 / 8.8)
    assert max(curve.coefficients) == pytest.approx(1.44, abs=1e-12)
    assert min(curve.coefficients) == pytest.approx(-1.08, abs=1e-12)
    assert curve.value(2.2 * -DEG) == pytest.approx(0.0, abs=1e-6)  # zero-lift angle


@pytest.mark.parametrize("coefs, monotone, message", [
    ((0.0, 0.5, 0.3, 0.8), False, "must increase strictly"),
    ((0.0, 0.5, 0.5, 0.8), False, "flat segment"),
    ((0.0, 0.3, 0.2), True, "strictly increasing"),
])
def test_lift_table_that_is_not_monotone_is_rejected(coefs, monotone, message):
    """Tables must be strictly increasing on the attached-flow branch (tabs: everywhere)."""
    with pytest.raises(InputError, match=message) as err:
        LiftCurve(tuple(np.linspace(0, 0.3, len(coefs))), coefs, name="mytable", monotone=monotone)
    assert err.value.field.startswith("mytable")


def test_lift_table_csv_round_trip_and_bad_file(tmp_path):
    """A table written to CSV loads back to the same knots (1e-9 relative); a bad header is named."""
    curve = tfoil_lift_curve(2.5)
    path = curve.to_csv(tmp_path / "foil_lift.csv")
    back = LiftCurve.from_csv(path)
    assert np.allclose(back.angles, curve.angles, rtol=1e-9, atol=1e-12)
    assert np.allclose(back.coefficients, curve.coefficients, rtol=1e-9, atol=1e-12)
    bad = tmp_path / "bad.csv"
    bad.write_text("alpha,lift\n0,0\n1,0.1\n")
    with pytest.raises(InputError, match="angle_deg"):
        LiftCurve.from_csv(bad)


def test_inverse_finds_every_branch():
    """inverse_on returns one angle per monotone branch and each reproduces the target (1e-12)."""
    curve = ACT.tfoil.lift
    target = 1.3  # reached before and after the positive stall
    sols = curve.inverse_on(target, 0.0, 40 * DEG)
    assert len(sols) == 2
    for x in sols:
        assert curve.value(x) == pytest.approx(target, abs=1e-12)


# ---------------------------------------------------------------- energy
def test_surface_energy_hand_value():
    """ΔJ = 1.1·[½K(b² − a²) + j(b − a)²/Δt²] for K = 1e5, j = 100, a = 0.1, b = 0.2, Δt = 0.1.

    = 1.1·(0.5·1e5·0.03 + 100·0.01/0.01) = 1.1·(1500 + 100) = 1760 J (exact arithmetic).
    """
    assert surface_energy(1e5, 100.0, 0.1, 0.1, 0.2, 0.1) == pytest.approx(1760.0, rel=1e-12)


@settings(max_examples=30, deadline=None)
@given(a=st.lists(st.floats(-0.26, 0.26), min_size=3, max_size=3),
       b=st.lists(st.floats(-0.26, 0.26), min_size=3, max_size=3), dt=st.floats(0.01, 0.2))
def test_energy_round_trip_identity(a, b, dt):
    """The hinge and recovery moments are conservative: ΔJ(a→b) + ΔJ(b→a) = 2·Σ(1+f)·j·(b−a)²/Δt².

    Tolerance 1e-9 of the magnitude of the terms.
    """
    a = (a[0], a[1], abs(a[2]))
    b = (b[0], b[1], abs(b[2]))
    there = ACT.driving_energy(a, b, dt)
    back = ACT.driving_energy(b, a, dt)
    kinetic = sum(2 * (1 + f) * j * (y - x) ** 2 / dt**2
                  for f, j, x, y in zip(ACT.friction, ACT.inertia, a, b))
    assert there + back == pytest.approx(kinetic, abs=1e-9 * (abs(there) + abs(back) + kinetic + 1.0))


def test_energy_vectorised_and_zero_move():
    """No move costs nothing; arrays of moves give the scalar values (identity)."""
    prev = (0.1, -0.05, 0.1)
    assert ACT.driving_energy(prev, prev, 0.05) == 0.0
    rng = np.random.default_rng(0)
    new = rng.uniform(ACT.limits.lower, ACT.limits.upper, size=(6, 3))
    vec = ACT.driving_energy(np.array(prev), new, 0.05)
    assert np.allclose(vec, [ACT.driving_energy(prev, tuple(x), 0.05) for x in new], rtol=1e-13)
    with pytest.raises(InputError, match="dt"):
        ACT.driving_energy(prev, prev, 0.0)


def test_hinge_model_rejects_negative_constants():
    """Negative moment constants are meaningless; the field is named."""
    with pytest.raises(InputError, match="lever"):
        HingeMomentModel(moment_slope=1.0, lever=-0.1, inertia=1.0, recovery=0.0)


# ---------------------------------------------------------------- servo
def test_servo_small_step_follows_first_order_lag():
    """Without saturation the response to a step is α_d(1 − e^{−t/T}) exactly (1e-12)."""
    servo = Servo(ActuatorLimits(), time_constant=0.15)
    target = np.array([0.2, -0.1, 0.1]) * DEG
    for n in range(1, 11):
        got = servo.step(target, 0.05)
        assert np.allclose(got, target * (1 - math.exp(-n * 0.05 / 0.15)), rtol=1e-12, atol=1e-15)


def test_servo_rate_and_angle_saturation():
    """A large demand moves at exactly 13.5 °/s and stops at the angle limits (0…15° for the tab)."""
    servo = Servo(ActuatorLimits(), time_constant=0.15)
    got = servo.step((30 * DEG, -30 * DEG, -5 * DEG), 0.1)
    assert np.allclose(got, (1.35 * DEG, -1.35 * DEG, 0.0), rtol=1e-12)
    for _ in range(200):
        got = servo.step((30 * DEG, -30 * DEG, 30 * DEG), 0.1)
    assert np.allclose(got, (15 * DEG, -15 * DEG, 15 * DEG), rtol=1e-12)


def test_servo_vectorised_over_many_sims():
    """A (n, 3) state steps each row as the single-row servo would (identity)."""
    limits = ActuatorLimits()
    many = Servo(limits, initial=np.zeros((4, 3)))
    demand = np.array([[0.1, 0.0, 0.05], [0.3, -0.3, 0.2], [0.0, 0.0, 0.0], [-0.01, 0.02, 0.01]])
    out = many.step(demand, 0.05)
    for row in range(4):
        assert np.allclose(out[row], Servo(limits).step(demand[row], 0.05), rtol=1e-14)


# ---------------------------------------------------------------- stability (§3)
def test_stability_check_hand_value():
    """Left side = |x_T|·2q·8.8·max|C_LT| + |x_F|·2q·5.28·0.046·15 (paper §3); margin = C55·ξ − that."""
    q = ACT.dynamic_pressure
    lhs = 32 * 2 * q * 8.8 * 1.44 + 39 * 2 * q * 5.28 * 0.69
    c55 = pitch_stiffness_from_gml(740e3, 200.0)
    rep = stability_check(ACT, c55, 3 * DEG)
    assert rep.actuator_moment == pytest.approx(lhs, rel=1e-12)
    assert rep.restoring_moment == pytest.approx(740e3 * 9.81 * 200 * 3 * DEG, rel=1e-12)
    assert rep.satisfied == (rep.margin > 0)
    # at zero-ish pitch allowance any RCS overpowers the hull
    assert not stability_check(ACT, c55, 1e-4).satisfied


# ---------------------------------------------------------------- bad input
def test_bad_actuator_inputs_are_named():
    """Non-positive speed and previous angles outside limits raise InputError naming the field."""
    with pytest.raises(InputError, match="speed"):
        ACT.at_speed(0.0)
    with pytest.raises(InputError, match="previous.tab"):
        ACT.validate_request((0.0, 0.0), (0.0, 0.0, -1 * DEG), 0.05)
    with pytest.raises(InputError, match="limits.tab"):
        ActuatorLimits(lower=(-0.2, -0.2, -0.1))
    assert ACT.rho == RHO_SEAWATER


def test_measured_tab_curve_can_replace_the_default(tmp_path):
    """A user's CSV curve with twice the Savitsky–Brown slope doubles the tab force (linearity, 1e-9)."""
    import dataclasses

    path = tmp_path / "tab.csv"
    path.write_text("angle_deg,cl\n0,0\n15,1.38\n")
    curve = LiftCurve.from_csv(path, monotone=True)
    custom = ActuatorSet(dataclasses.replace(ACT.tfoil), dataclasses.replace(ACT.tab, lift=curve), ACT.speed)
    ang = (0.0, 0.0, 8 * DEG)
    ff_default = ACT.lifts(ang)[1]
    assert custom.lifts(ang)[1] == pytest.approx(2 * ff_default, rel=1e-9)


def test_shipped_lift_tables_equal_their_generators():
    """The CSV tables in ridecontrol/data are the default curves (written with 10 significant digits)."""
    from importlib.resources import files

    from ridecontrol.actuators.lift import trim_tab_lift_curve

    data = files("ridecontrol") / "data"
    for name, curve, monotone in (("tfoil_lift_naca2412_ar2.5.csv", ACT.tfoil.lift, False),
                                  ("trim_tab_lift_savitsky_brown.csv", trim_tab_lift_curve(), True)):
        shipped = LiftCurve.from_csv(data / name, monotone=monotone)
        assert np.allclose(shipped.angles, curve.angles, rtol=1e-9, atol=1e-12)
        assert np.allclose(shipped.coefficients, curve.coefficients, rtol=1e-9, atol=1e-12)


def test_stability_check_paper_literal_form():
    """include_flap=False uses C_LT at the fin's ±15° with the flap neutral: C_L(15°) by the hand formula (1e-5)."""
    q = ACT.dynamic_pressure
    cl = max(abs(hand_tfoil_cl(15 * DEG)), abs(hand_tfoil_cl(-15 * DEG)))
    lhs = 32 * 2 * q * 8.8 * cl + 39 * 2 * q * 5.28 * 0.69
    rep = stability_check(ACT, 2.0e9, 5 * DEG, include_flap=False)
    assert rep.actuator_moment == pytest.approx(lhs, rel=1e-5)
    assert rep.actuator_moment < stability_check(ACT, 2.0e9, 5 * DEG).actuator_moment
