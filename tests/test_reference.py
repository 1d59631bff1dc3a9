"""Checks of the reference solutions: series, FE Couette, FV conduction, data.

The grid solvers are verified against the closed forms in reference.analytic
before anything else uses them to judge SPH.
"""

import math

import numpy as np
import pytest

from reference import analytic, experiments
from reference.analytic import couette_fixed, couette_moving, slab_conduction
from reference.analytic import composite_slab_conduction
from reference.fipy_conduction import COPPER_PLATE, STEEL_SECOND, conduction_reference, solve_conduction
from reference.refine import refine_until
from reference.skfem_couette import couette_reference, solve_couette

# Series: the tail bounds in analytic.py give SERIES_TOL (1e-12) per evaluation;
# 1e-10 leaves room for the rounding of ~10 terms and finite-difference checks.
TOL_SERIES = 1e-10
# FE Couette vs series, fraction of u0 (required accuracy of the brief; measured
# 3.8e-5 at t = 5e-3 gap^2/nu, < 1e-5 from 1e-2 on, see skfem_couette docstring).
TOL_SKFEM = 1e-4
# FiPy vs series for the copper plate, kelvin (required accuracy of the brief;
# measured 1.5e-3 K at 0.02 L^2/alpha, < 6e-4 K later, see fipy_conduction).
TOL_FIPY_K = 0.01
# Observed spatial order of the bimaterial FV solution (cell-centred FV with
# harmonic face conductivity is second order when the interface is a face);
# measured 1.999 from n = 40, 80, 160 cells.
EXPECTED_ORDER = 2.0
TOL_ORDER = 0.2
# Steady state after 10 slowest diffusion times: the exact transient is below
# 85 K * exp(-(pi/2)^2 * 10) ~ 2e-9 K; measured CN residue 4e-6 K.
TOL_STEADY_K = 1e-4

# Morris et al. (1997) scale: gap 1 mm, water-like nu, u0 = 1.25e-5 m/s (any
# values would do; the checks are relative to u0 and gap^2/nu).
GAP, NU, U0 = 1e-3, 1e-6, 1.25e-5
T_DIFF = GAP**2 / NU
Y = np.linspace(0.0, GAP, 201)

ALPHA_CU = COPPER_PLATE["k"] / (COPPER_PLATE["rho"] * COPPER_PLATE["cp"])
L_PLATE = COPPER_PLATE["length"]
X = np.linspace(0.0, L_PLATE, 201)


# ---------------------------------------------------------------- series ----

@pytest.mark.parametrize("solution", [couette_fixed, couette_moving])
def test_couette_series_boundary_and_initial(solution):
    t = T_DIFF * np.array([1e-6, 1e-3, 0.05, 0.3, 2.0])
    u = solution(Y[np.newaxis, :], t[:, np.newaxis], U0, GAP, NU)
    wall_top = U0 if solution is couette_moving else 0.0
    assert np.abs(u[:, 0]).max() <= TOL_SERIES * U0
    assert np.abs(u[:, -1] - wall_top).max() <= TOL_SERIES * U0
    u_start = solution(Y, 0.0, U0, GAP, NU)
    assert np.all(u_start[1:-1] == U0) and u_start[0] == 0.0 and u_start[-1] == wall_top
    # Just after the start the interior away from the walls is still at u0.
    core = (Y > 0.2 * GAP) & (Y < 0.8 * GAP)
    early = solution(Y[core], 1e-4 * T_DIFF, U0, GAP, NU)
    assert np.abs(early - U0).max() <= TOL_SERIES * U0


@pytest.mark.parametrize("solution", [couette_fixed, couette_moving])
def test_couette_series_satisfies_pde(solution):
    # Central differences: u_t - nu u_yy = O(dt^2, dy^2); with the steps below the
    # truncation is ~1e-5 of |u_t| at t = 0.01 gap^2/nu (measured), 1e-4 bounds it.
    dy, dt = 1e-3 * GAP, 1e-5 * T_DIFF
    y = GAP * np.array([0.1, 0.37, 0.5, 0.9])
    for t in T_DIFF * np.array([0.01, 0.1, 0.5]):
        u_t = (solution(y, t + dt, U0, GAP, NU) - solution(y, t - dt, U0, GAP, NU)) / (2 * dt)
        u_yy = (solution(y + dy, t, U0, GAP, NU) - 2 * solution(y, t, U0, GAP, NU)
                + solution(y - dy, t, U0, GAP, NU)) / dy**2
        assert np.abs(u_t - NU * u_yy).max() <= 1e-4 * np.abs(u_t).max()


@pytest.mark.parametrize("solution", [couette_fixed, couette_moving])
def test_series_forms_agree(solution):
    # The images form (early) and the Fourier form (late) must meet at the switch,
    # and the adaptive choice must equal a long forced Fourier sum.
    tau = analytic._TAU_SWITCH
    t = T_DIFF * np.array([tau * (1 - 1e-9), tau, 1e-3, 1e-2])
    adaptive = solution(Y[np.newaxis, :], t[:, np.newaxis], U0, GAP, NU)
    fourier = solution(Y[np.newaxis, :], t[:, np.newaxis], U0, GAP, NU, n_terms=4000)
    assert np.abs(adaptive - fourier).max() <= TOL_SERIES * U0
    assert np.abs(adaptive[0] - adaptive[1]).max() <= 1e-7 * U0


def test_couette_moving_reaches_plane_couette():
    u = couette_moving(Y, 20 * T_DIFF, U0, GAP, NU)
    assert np.abs(u - U0 * Y / GAP).max() <= TOL_SERIES * U0


def test_slab_series_boundary_initial_and_insulation():
    T_left, T_init = COPPER_PLATE["T_left"], COPPER_PLATE["T_init"]
    t = L_PLATE**2 / ALPHA_CU * np.array([1e-4, 0.01, 0.1, 1.0])
    T = slab_conduction(X[np.newaxis, :], t[:, np.newaxis], T_left, T_init, L_PLATE, ALPHA_CU)
    assert np.abs(T[:, 0] - T_left).max() <= TOL_SERIES * abs(T_left - T_init)
    # Insulated face: one-sided difference of the even extension vanishes.
    dx = 1e-4 * L_PLATE
    gradient = (slab_conduction(L_PLATE, t, T_left, T_init, L_PLATE, ALPHA_CU)
                - slab_conduction(L_PLATE - dx, t, T_left, T_init, L_PLATE, ALPHA_CU)) / dx
    assert np.abs(gradient).max() * L_PLATE <= 1e-3 * abs(T_left - T_init)
    start = slab_conduction(X, 0.0, T_left, T_init, L_PLATE, ALPHA_CU)
    assert start[0] == T_left and np.all(start[1:] == T_init)
    late = slab_conduction(X, 50 * L_PLATE**2 / ALPHA_CU, T_left, T_init, L_PLATE, ALPHA_CU)
    assert np.abs(late - T_left).max() <= TOL_SERIES


def test_series_broadcast_shape():
    u = couette_fixed(np.zeros((3, 1)), np.ones((1, 4)), U0, GAP, NU)
    assert u.shape == (3, 4)
    with pytest.raises(ValueError):
        couette_fixed(0.5 * GAP, -1.0, U0, GAP, NU)


def test_closed_forms_of_statics():
    assert analytic.hydrostatic_pressure(2.0, 1000.0, 9.81) == pytest.approx(19620.0)
    # Paper's case: p falls from 0 to -450 Pa over 9 m, so the force points to +x.
    assert analytic.pressure_gradient_force(0.0, -450.0, 9.0, 1000.0) == pytest.approx(0.05)


# ------------------------------------------------------------ scikit-fem ----

@pytest.mark.parametrize("moving, exact", [(False, couette_fixed), (True, couette_moving)])
def test_skfem_couette_matches_series(moving, exact):
    # 1e-3 gap^2/nu is five times earlier than the old fixed discretisation could serve
    fractions = np.array([1e-3, 0.01, 0.05, 0.2, 1.0])
    times = fractions * T_DIFF
    u = solve_couette(Y, times, U0, GAP, NU, moving=moving)
    assert u.shape == (times.size, Y.size)
    error = np.abs(u - exact(Y[np.newaxis, :], times[:, np.newaxis], U0, GAP, NU)).max()
    assert error <= TOL_SKFEM * U0


@pytest.mark.parametrize("moving, exact", [(False, couette_fixed), (True, couette_moving)])
def test_couette_reference_states_an_honest_error_estimate(moving, exact):
    """The refined reference's own estimate (two levels' difference) bounds its true error."""
    times = np.array([1e-3, 0.05]) * T_DIFF
    ref = couette_reference(Y, times, U0, GAP, NU, moving)
    true = np.abs(ref.values - exact(Y[np.newaxis, :], times[:, np.newaxis], U0, GAP, NU)).max()
    assert ref.converged and ref.error_estimate <= 1e-5 * U0
    assert true <= ref.error_estimate


def test_refine_until_stops_at_the_tolerance_and_reports_non_convergence():
    """A second-order sequence 1 + 2^(-2 l): stops at the first level whose difference is <= tol;
    a sequence that never settles is returned with converged False, not refused."""
    r = refine_until(lambda level: np.array([1.0 + 4.0 ** -level]), tol=1e-3, max_levels=8)
    assert r.converged and r.level == 6 and r.error_estimate == pytest.approx(3 * 4.0 ** -6)
    bad = refine_until(lambda level: np.array([float(level)]), tol=1e-3, max_levels=3)
    assert not bad.converged and bad.error_estimate == 1.0


# ------------------------------------------------------------------ FiPy ----

def test_fipy_single_material_matches_series():
    p = COPPER_PLATE
    times = L_PLATE**2 / ALPHA_CU * np.array([0.02, 0.05, 0.1, 0.2, 0.5])
    T = solve_conduction(X, times, **p)
    assert T.shape == (times.size, X.size)
    exact = slab_conduction(X[np.newaxis, :], times[:, np.newaxis],
                            p["T_left"], p["T_init"], L_PLATE, ALPHA_CU)
    assert np.abs(T - exact).max() <= TOL_FIPY_K


@pytest.mark.slow  # 46 s (CI over 20 min on the 2-core AMD machine of 2026-12-18); test_conduction's aluminium-plate run uses the same adapted reference
def test_fipy_reference_adapts_to_the_aluminium_plate():
    """The plate of issue 13 (5 cm of aluminium, outputs every 0.3 s from 0.012 L^2/alpha): the
    refined reference is within its own estimate of the series, and that within 0.01 K."""
    p = {"T_left": 350.0, "T_init": 290.0, "length": 0.05, "k": 237.0, "rho": 2700.0, "cp": 897.0}
    alpha = p["k"] / (p["rho"] * p["cp"])
    x = np.linspace(0.0, p["length"], 101)
    times = 0.3 * np.array([1.0, 2.0, 5.0, 20.0])
    ref = conduction_reference(x, times, **p)
    exact = slab_conduction(x[np.newaxis, :], times[:, np.newaxis], p["T_left"], p["T_init"], p["length"], alpha)
    true = np.abs(ref.values - exact).max()
    assert ref.converged and ref.error_estimate <= TOL_FIPY_K
    assert true <= ref.error_estimate


def test_composite_slab_series_reduces_to_one_material():
    """Two equal materials: the composite eigenfunction series is the single-slab series."""
    p = COPPER_PLATE
    t = L_PLATE**2 / ALPHA_CU * np.array([1e-3, 0.05, 0.5])
    both = composite_slab_conduction(X[np.newaxis, :], t[:, np.newaxis], p["T_left"], p["T_init"], L_PLATE,
                                     p["k"], p["rho"], p["cp"], p["k"], p["rho"], p["cp"], 0.37 * L_PLATE)
    one = slab_conduction(X[np.newaxis, :], t[:, np.newaxis], p["T_left"], p["T_init"], L_PLATE, ALPHA_CU)
    assert np.abs(both - one).max() <= TOL_SERIES * abs(p["T_left"] - p["T_init"])


def test_fipy_bimaterial_matches_the_composite_slab_series():
    """FiPy (harmonic face conductivity, interface on a face) against the eigenfunction series of
    the copper | steel slab, as the single-material reference is checked (issue 13 item 10)."""
    p = COPPER_PLATE
    times = _slowest_diffusion_time() * np.array([0.01, 0.05])
    ref = conduction_reference(X, times, **p, **STEEL_SECOND, interface=0.5 * L_PLATE)
    exact = composite_slab_conduction(X[np.newaxis, :], times[:, np.newaxis], p["T_left"], p["T_init"],
                                      L_PLATE, p["k"], p["rho"], p["cp"], STEEL_SECOND["k2"],
                                      STEEL_SECOND["rho2"], STEEL_SECOND["cp2"], 0.5 * L_PLATE)
    assert np.abs(ref.values - exact).max() <= TOL_FIPY_K


def _bimaterial(n_cells, times, **kwargs):
    return solve_conduction(X, times, **COPPER_PLATE, **STEEL_SECOND,
                            interface=0.5 * L_PLATE, n_cells=n_cells, **kwargs)


def _slowest_diffusion_time():
    # Rayleigh quotient: the slowest decay rate is at least (pi/2)^2 k_min/(rho cp)_max/L^2.
    k_min = min(COPPER_PLATE["k"], STEEL_SECOND["k2"])
    c_max = max(COPPER_PLATE["rho"] * COPPER_PLATE["cp"], STEEL_SECOND["rho2"] * STEEL_SECOND["cp2"])
    return L_PLATE**2 * c_max / k_min


def test_fipy_bimaterial_converges_at_second_order():
    times = [0.05 * _slowest_diffusion_time()]
    fields = {n: _bimaterial(n, times)[0] for n in (40, 80, 160)}
    d_coarse = np.abs(fields[40] - fields[80]).max()
    d_fine = np.abs(fields[80] - fields[160]).max()
    order = np.log2(d_coarse / d_fine)
    assert abs(order - EXPECTED_ORDER) <= TOL_ORDER


def test_fipy_bimaterial_reaches_steady_state():
    t_slow = _slowest_diffusion_time()
    # Large uniform steps: the transient is long gone, only the limit is checked.
    T = _bimaterial(40, [10 * t_slow], dt=0.25 * t_slow)
    assert np.abs(T - COPPER_PLATE["T_left"]).max() <= TOL_STEADY_K


# ------------------------------------------------------------ experiments ---

@pytest.mark.parametrize("loader, columns, decreasing", [
    (experiments.koshizuka_oka_front, ["T", "Z"], False),
    (experiments.martin_moyce_front, ["T", "Z"], False),
    (experiments.martin_moyce_height, ["tau", "H"], True),
])
def test_experiment_loaders(loader, columns, decreasing):
    data = loader()
    assert list(data.columns) == columns and len(data) > 5
    time, value = data[columns[0]].to_numpy(), data[columns[1]].to_numpy()
    assert np.all(np.diff(time) > 0)
    assert np.all(np.diff(value) < 0) if decreasing else np.all(np.diff(value) > 0)
    assert value[0] == pytest.approx(1.0)  # every series starts from the column at rest


# ------------------------------------------------------------------ shallow water (issue 14) ----

def test_nswe_keeps_a_lake_at_rest_over_a_beach_and_dry_land():
    """Audusse's hydrostatic reconstruction: still water over a 1:5 beach that rises on to dry land stays
    still to round-off (bound: thresholds.toml)."""
    from conftest import assert_bounds
    from reference.nswe import Solver

    x = np.arange(-2.0, 10.0, 0.05) + 0.025
    z = np.where(x < 5.0, -x / 5.0, -1.0)
    h = np.maximum(-z, 0.0)
    s = Solver(x=x, z=z, h=h.copy(), hu=np.zeros_like(h))
    s.advance(20.0)
    assert s.t == pytest.approx(20.0)
    assert_bounds("solitary-beach/nswe[lake at rest]", {"lake_at_rest_max_speed": float(np.abs(s.velocity()).max()),
                                     "lake_at_rest_depth_change": float(np.abs(s.h - h).max())})


def test_nswe_bed_friction_slows_a_sliding_layer_as_the_quadratic_law():
    """The shallow-water reference's bed stress tau = rho Cf |u| u on a uniform layer sliding over a flat
    bed: u(t) = u0 / (1 + Cf u0 t / h), deep (h = 1) and thin (h = 1e-4, where the stress is stiff: the
    split step is exact for it, so it neither overshoots nor stalls).  Read mid-flume, out of reach of the
    walls' waves by t = 10 (bound: thresholds.toml)."""
    from conftest import assert_bounds
    from reference.nswe import Solver

    x = np.arange(0.0, 100.0, 0.1) + 0.05
    mid = np.abs(x - 50.0) < 5.0
    worst = 0.0
    for depth in (1.0, 1e-4):
        u0, cf = 0.5, 0.05
        s = Solver(x=x, z=np.full_like(x, -1.0), h=np.full_like(x, depth), hu=np.full_like(x, u0 * depth),
                   friction=cf)
        s.advance(10.0)
        worst = max(worst, float(np.abs(s.velocity()[mid] / (u0 / (1.0 + cf * u0 * 10.0 / depth)) - 1.0).max()))
    assert_bounds("solitary-beach/nswe[bed friction]", {"decay_rel_error": worst})


def test_lab_runup_fit_reads_the_issue_value_and_refuses_outside_the_runs():
    """Synolakis' 77 measured run-ups (bp4_lab_runup.csv): the local fit at H/d = 0.3 lands on the issue's
    R/d = 0.55 within the runs' own scatter there; outside the runs' H/d range there is no lab value."""
    from reference.solitary import bp4_lab_runup, lab_runup_near

    runs = bp4_lab_runup()
    assert len(runs) == 77 and runs.H_over_d.is_monotonic_increasing
    fit, n, scatter = lab_runup_near(0.3)
    assert n >= 4 and abs(fit - 0.55) / 0.55 <= max(scatter, 0.01)
    assert lab_runup_near(0.7) is None and lab_runup_near(0.001) is None
    # what solitary-beach compares a run with: the issue's value at 0.3, the fit elsewhere, none off the lab's slope
    from cases import solitary_beach as sb

    assert sb.lab_runup(sb.Config())[0] == 0.55
    assert sb.lab_runup(sb.Config(H_over_d=0.2))[0] == pytest.approx(lab_runup_near(0.2)[0])
    assert all(math.isnan(v) for v in (*sb.lab_runup(sb.Config(beach_cot=10.0)),
                                       *sb.lab_runup(sb.Config(H_over_d=0.7))))


def test_the_law_applies_to_waves_that_do_not_break_on_that_slope():
    """Synolakis' law is solitary-beach's reference run-up only for a wave that climbs the beach unbroken:
    the issue's H/d <= 0.045 on the lab's 1:19.85, scaled elsewhere as Grilli et al.'s (1997) slope parameter
    S0 = 1.521 tan(beta) / sqrt(H/d), whose own no-breaking bound (S0 > 0.37) it stays within 5 % of."""
    from cases import solitary_beach as sb
    from reference.solitary import law_max_h_over_d

    assert law_max_h_over_d(19.85) == pytest.approx(0.045)
    for cot in (2.75, 5.0, 10.0, 40.0, 100.0):
        grilli = (1.521 / (0.37 * cot)) ** 2
        assert law_max_h_over_d(cot) == pytest.approx(min(grilli, 0.8), rel=0.05)
    assert sb.Config(H_over_d=0.045).law_applies() and not sb.Config(H_over_d=0.046).law_applies()
    assert sb.Config(H_over_d=0.1, beach_cot=10.0).law_applies()          # unbroken on 1:10 (bound 0.177)
    assert not sb.Config(H_over_d=0.03, beach_cot=40.0).law_applies()     # breaks on 1:40 (bound 0.011)


@pytest.mark.parametrize("H_over_d, cot", [(0.1, 19.85), (0.6, 10.0)])
def test_solitary_beach_default_end_is_past_the_maximum_runup(H_over_d, cot):
    """solitary-beach's default end (Config.run_time) comes after the maximum run-up of the shallow-water
    model with the case's friction for a wave and a slope the old fixed 45 T was not set for (SPH's
    maximum comes earlier than the model's in every stored run; bound: thresholds.toml)."""
    from cases import solitary_beach as sb
    from conftest import assert_bounds
    from reference.nswe import plane_beach_solitary

    cfg = sb.Config(H_over_d=H_over_d, beach_cot=cot)
    t_end = cfg.run_time() / cfg.T
    times = list(np.arange(1.0, t_end + 20.0, 1.0))
    _, shore, runup = plane_beach_solitary(H_over_d, cot, times, dx=0.02, friction=cfg.bed_friction)
    t_max = float(shore[np.argmax(shore[:, 1] >= runup - 1e-12), 0])
    assert_bounds("solitary-beach[default end]", {"end_after_max_runup_over_T": t_end - t_max})


def test_nswe_runup_follows_synolakis_law():
    """The non-breaking BP4 wave (H/d = 0.0185, 1:19.85) in the shallow-water reference runs up to
    Synolakis' (1987) law within the NTHMP's 5 % (bound: thresholds.toml)."""
    from conftest import assert_bounds
    from reference.nswe import plane_beach_solitary
    from reference.solitary import synolakis_runup

    _, shore, runup = plane_beach_solitary(0.0185, 19.85, [50.0, 60.0], dx=0.02)
    law = float(synolakis_runup(0.0185, 19.85))
    assert shore[-1, 1] == pytest.approx(runup)   # the maximum is reached by t/T = 60 and held
    assert_bounds("solitary-beach/nswe[BP4 non-breaking]", {"runup_rel_error_law": abs(runup - law) / law})


def test_nswe_record_inflow_travels_and_doubles_at_a_wall():
    """A small pulse (A/d = 0.01) sent in from a surface record, the way composite-beach drives BP5 from the
    lab's incident gauge: it arrives 5 m on at the simple wave's crest speed 3 sqrt(g (d + A)) - 2 sqrt(g d)
    and runs up a vertical wall to twice the height it had on the way (linear reflection); a still record
    keeps the water still (bounds: thresholds.toml)."""
    from conftest import assert_bounds
    from reference.nswe import composite_beach_from_record

    d, A, tau, g, t0 = 0.2, 0.002, 0.5, 9.81, 2.0
    t = np.arange(0.0, 12.0, 0.01)
    bed = np.array([[0.0, 0.0], [10.0, 0.0]])
    r = composite_beach_from_record(bed, d, 0.0, t, A / np.cosh((t - t0) / tau) ** 2, t[1:], {"g5": 5.0},
                                    dx=0.005, g=g)
    k = int(np.nanargmax(r["g5"]))
    c = 3.0 * math.sqrt(g * (d + A)) - 2.0 * math.sqrt(g * d)
    still = composite_beach_from_record(bed, d, 0.0, t, 0.0 * t, t[1:200], {"g5": 5.0}, dx=0.005, g=g)
    assert_bounds("composite-beach/nswe[linear reflection]", {
        "arrival_rel_error": abs((r["t"][k] - t0) / (5.0 / c) - 1.0),
        "wall_doubling_error": abs(r["wall_max"] / (2.0 * r["g5"][k]) - 1.0),
        "still_record_level": float(np.abs(still["g5"]).max())})


def test_sgn_carries_its_soliton_at_second_order():
    """The dispersive reference (reference/sgn.py) on its exact solitary wave, H/d = 0.3 over a flat bed,
    20 T of travel (23 d): shape error max |h - h_exact| / H at two spacings, their observed order, and the
    water's volume (bounds: thresholds.toml, solitary-beach/sgn[soliton])."""
    from conftest import assert_bounds
    from reference import sgn

    A, errs, mass = 0.3, [], 0.0
    for dx in (0.05, 0.025):
        x = np.arange(0.0, 60.0 + 1e-9, dx)
        h, v = sgn.soliton(x, 15.0, A)
        s = sgn.Solver(x=x, b=-np.ones_like(x), h=h, v=v)
        assert s.advance(20.0)
        exact, _ = sgn.soliton(x, 15.0, A, t=s.t)
        errs.append(float(np.abs(s.h - exact).max()) / A)
        mass = max(mass, abs(float(np.sum(s.h - h))) * dx)
    assert_bounds("solitary-beach/sgn[soliton]", {"shape_error": errs[0], "volume_change": mass,
                                                  "observed_order": math.log2(errs[0] / errs[1])})


def test_sgn_keeps_still_water_still_over_a_beach():
    """Still water over BP4's beach, from a wall in 0.05 d of water: nothing moves (the pressure term is
    g h (h + b)_x, zero on a level surface; bound: thresholds.toml, solitary-beach/sgn[lake at rest])."""
    from conftest import assert_bounds
    from reference import sgn
    from reference.nswe import plane_beach_bed

    x = np.arange(1.0, 30.0 + 1e-9, 0.05)
    b = plane_beach_bed(x, 19.85)
    s = sgn.Solver(x=x, b=b, h=-b, v=np.zeros_like(x))
    assert s.advance(10.0)
    assert_bounds("solitary-beach/sgn[lake at rest]",
                  {"lake_at_rest_max_speed": float(np.abs(s.v).max()),
                   "lake_at_rest_depth_change": float(np.abs(s.h + b).max())})


def test_sgn_inflow_sends_a_solitary_record_downstream():
    """The dispersive reference driven by a surface record (reference/sgn.composite_beach_from_record): the
    record of its own soliton, A/d = 0.1 over d = 0.2 m, sent in at x = 0 reaches a gauge 4 m on with the
    soliton's height and at its speed sqrt(g (d + A)) (bounds: thresholds.toml, composite-beach/sgn[inflow])."""
    from conftest import assert_bounds
    from reference import sgn

    d, A, g = 0.2, 0.02, 9.81
    c, k = math.sqrt(g * (d + A)), math.sqrt(3 * A / (4 * d * d * (d + A)))
    t = np.arange(0.0, 8.0, 0.02)
    eta = A / np.cosh(k * c * (t - 2.0)) ** 2
    t_out = np.arange(0.02, 5.5, 0.005)
    r = sgn.composite_beach_from_record(np.array([[0.0, 0.0], [10.0, 0.0]]), d, 0.0, t, eta, t_out, {"g": 4.0},
                                        dx=0.02, cfl=0.5)
    i = int(np.nanargmax(r["g"]))
    y0, y1, y2 = r["g"][i - 1:i + 2]
    off = 0.5 * (y0 - y2) / (y0 - 2.0 * y1 + y2)   # the parabola through the three highest samples
    peak, t_peak = y1 - 0.25 * (y0 - y2) * off, t_out[i] + off * 0.005
    assert math.isnan(r["t_break"])
    assert_bounds("composite-beach/sgn[inflow]", {"peak_rel_error": abs(peak / A - 1.0),
                                                  "arrival_error_s": abs(t_peak - (2.0 + 4.0 / c))})


@pytest.mark.parametrize("case", ["A", "B"])
def test_sgn_reproduces_the_lab_shoaling_of_bp5(case):
    """BP5 in the dispersive reference from the lab's G4 (cases.composite_beach.sgn_comparison, sgn_dx =
    0.01 m): its crests at G5..G10 against the lab's, and for case A (no breaking) its wall run-up; case B
    passes McCowan's limit after G9 (bounds: thresholds.toml, composite-beach/sgn[case A|B])."""
    from conftest import assert_bounds
    from cases import composite_beach as cb

    m, df = cb.sgn_comparison(cb.Config(case=case), 290.0)
    assert list(df.columns) == ["t", "G5", "G6", "G7", "G8", "G9", "G10", "wall"]
    assert_bounds(f"composite-beach/sgn[case {case}]", m)


def test_sgn_record_for_a_nested_run_of_bp5():
    """The record a nested SPH run takes over from the dispersive reference (cases.composite_beach.sgn_record,
    record=sgn): run on past its breaking point (past_break), the reference reads at G8 exactly what it read
    before the break; its depth-averaged velocity at the crest stands within a few per cent of the
    permanent-form wave's c eta / (h + eta) (c = sqrt(g (h + H))), the relation the elevation-driven piston
    uses, and below the shallow-water simple wave's 2 (sqrt(g (h + H)) - sqrt(g h)); the record is finite,
    and where the piston cuts it (its first crest plus the travel time to the wall, cb.record_cut) it reads
    still water, the unbroken reflection after it (bounds: thresholds.toml, composite-beach/sgn record)."""
    from conftest import assert_bounds
    from cases import composite_beach as cb
    from reference.sgn import composite_beach_from_record

    lab = cb.load("bp5_gauges_B.csv")
    bed, x4, t, eta = cb.lab_incident_record("B", 0.218, 9.81)
    x8, h8 = 20.86, 0.126
    t_out = np.arange(t[0], 276.0, 0.01)
    run = dict(dx=0.02, cfl=0.5)
    on = composite_beach_from_record(bed, 0.218, x4, t, eta, t_out, {"G8": x8}, past_break=True, **run)
    off = composite_beach_from_record(bed, 0.218, x4, t, eta, t_out, {"G8": x8}, **run)
    assert on["t_break"] == off["t_break"] and 275.0 < off["t_break"] < 276.0
    live = np.isfinite(off["G8"])
    assert np.array_equal(on["G8"][live], off["G8"][live]) and np.array_equal(on["u"]["G8"][live], off["u"]["G8"][live])
    assert np.isfinite(on["G8"]).all()                     # past the break it reads on
    tr, er, ur = cb.sgn_record(cb.Config(case="B", sgn_dx=0.02), x8)
    assert np.isfinite(er).all() and np.isfinite(ur).all()
    from cases import _flume as fl

    k = int(np.argmin(np.abs(tr - fl.first_peak(tr, er)[1])))   # the incident crest
    H, u = float(er[k]), float(ur[k])
    c = math.sqrt(9.81 * (h8 + H))
    assert u < 2.0 * (c - math.sqrt(9.81 * h8))
    # the piston cuts it at its first crest plus the travel time to the wall, before the unbroken model's
    # reflection (higher than the incident crest here) comes back; it reads still water there
    t_cut = cb.record_cut(tr, er, bed, 0.218, x8, 9.81)
    assert t_cut == pytest.approx(tr[k] + cb.travel_time(bed, 0.218, x8, float(bed[-1, 0]), 9.81))
    assert abs(np.interp(t_cut, tr, er)) < cb.CUT_LEFT * H and er[tr > t_cut + 0.5].max() > H
    assert_bounds("composite-beach/sgn record", {
        "crest_rel_error_lab_G8": abs(H - float(lab.G8.max())) / float(lab.G8.max()),
        "crest_velocity_over_permanent_form": u / (c * H / (h8 + H)) - 1.0}, "both")
