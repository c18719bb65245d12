"""Cost of the wheel-ground evaluation (terra.interface) for a six-wheel rover, against baselines in the same process.

Run: ``python benchmarks/bench_interface.py``. For each contact model it prints the CPU time (process time, so
that other jobs on a shared machine inflate it less than wall time; the minimum over 7 repeats) of

* ``evaluate_many`` for six wheels (the rover's right-hand side: one fused pass, :mod:`terra.batch_contact`);
* six ``evaluate`` calls (one wheel at a time through the same interface);
* the straightforward per-wheel loop over the public laws (``terra.contact.contact_forces_at_velocities`` and
  ``terra.lateral.side_wall_bulldozing`` with the same pressure law, after the same contact geometry), which is
  what the interface would do without the fused pass,

and the ratios. Wheels: MER, dry sand, sinkages 9-13 mm, slip 0.2, a small side slip; the deformable terrain
has ruts under the middle and rear wheels (as in the rover after the front wheels passed). The soft-soil
contacts carry the transient shear states (at their steady values here); the public loop is evaluated with the
steady laws at the same slip velocities, which is what those states reproduce.

Then ``evaluate_many`` against terra at the baseline revision ``--baseline`` (default :data:`BASELINE_REV`, main
before the speed-ups of issue 13; imported beside the present terra by ``benchmarks/baseline_packages.py``), the
same cases built with each, timed alternately (``--alternations`` of 50 calls each side, the best of each side),
and the largest difference of their forces (the speed-ups change no number).

Run: ``python benchmarks/bench_interface.py [--baseline REV] [--alternations 20]``; ``--baseline`` :data:`ISSUE16_REV`
compares with the contact before issue 16's laws (combined and transient shear, the kink split; the issue allows
1.20x).
"""
from __future__ import annotations

import argparse
import importlib
import inspect
import time
import timeit

import numpy as np

import baseline_packages

import terra
from terra.contact import contact_forces_at_velocities
from terra.contact_frame import contact_geometry
from terra.interface import SoftSoilContact, WheelState
from terra.lateral import side_wall_bulldozing
from terra.multipass import reloading_law
from terra.transient_shear import relaxation_length, rim_speed_scale


#: main before the speed-ups of issue 13 (the rover-flat benchmark's "before")
BASELINE_REV = "8f4ed87"
#: main before issue 16's contact laws
ISSUE16_REV = "e730658"


def cpu_us(fn, number: int = 300, repeat: int = 7) -> float:
    """Minimum over ``repeat`` runs of the process time per call, us."""
    return min(timeit.repeat(fn, number=number, repeat=repeat, timer=time.process_time)) / number * 1e6


def per_wheel_public_loop(model, terrain, P, R, V, W):
    """The per-wheel loop over the public laws (steady-state soft soil, forward travel): geometry, Eqs. 14-17 with
    the combined shear at the slip velocities, the rut's shear history, side-wall bulldozing."""
    out = []
    for k in range(len(P)):
        geo = contact_geometry(P[k:k + 1], R[k:k + 1], V[k:k + 1], W[k:k + 1], model.radius, terrain)
        z = float(np.clip(geo.z[0], 0.0, model.radius))
        theta_1 = np.arccos(1.0 - z / model.radius)
        pt = geo.point[0]
        soil = terrain.soil(pt[0], pt[1])
        memory = terrain.soil_memory(pt[0], pt[1])
        virgin = terra.contact.bekker_law(model.wheel, soil)
        law = reloading_law(memory.z_s, memory.z_u, memory.p_u, memory.k_u, virgin)
        e_x, e_y = geo.frame[0, :2, 0], geo.frame[0, :2, 1]
        h = (memory.shear_x * e_x[0] + memory.shear_y * e_x[1], memory.shear_x * e_y[0] + memory.shear_y * e_y[1],
             memory.reload_fraction * soil.K)
        v_x, v_y, rim = float(geo.v_x[0]), float(geo.v_y[0]), model.radius * float(geo.omega[0])
        f = contact_forces_at_velocities(model.wheel, soil, theta_1, rim, v_x, v_y, speed_floor=model.speed_floor,
                                         exit_angle=model.exit_angle, pressure=law, shear_history=h,
                                         lateral_modulus=model.lateral.K_y)
        share = v_y / max(np.hypot(v_x, v_y), model.speed_floor)
        F_y = f.lateral_shear + side_wall_bulldozing(model.wheel, soil, model.lateral, theta_1, share,
                                                     exit_angle=model.exit_angle)
        out.append((f.normal_force, f.drawbar_pull, f.torque, F_y, law(z)))
    return out


def steady_states(model, terrain, P, R, V, W):
    """The transient shear states of the six wheels at their steady values, u_bar = L v_s / D."""
    if model.n_states == 0:
        return np.zeros((len(P), 0))
    geo = contact_geometry(P, R, V, W, model.radius, terrain)
    theta_1 = np.arccos(1.0 - np.clip(geo.z, 0.0, model.radius) / model.radius)
    rim = model.radius * geo.omega
    L, D = relaxation_length(theta_1, model.exit_angle, model.radius), rim_speed_scale(rim, model.speed_floor)
    S = np.tile(model.initial_state(), (len(P), 1))
    S[:, model.state_layout.index("shear_x")] = L / D * (rim - geo.v_x)
    S[:, model.state_layout.index("shear_y")] = L / D * geo.v_y
    return S


def build_cases(package):
    """The six-wheel cases (name -> (model, terrain, positions)) built with the terra package ``package`` (terra, or
    a baseline revision of it), and the rotations, velocities, angular velocities of the wheels."""
    sub = {name: importlib.import_module(f"{package.__name__}.{name}") for name in
           ("interface", "lateral", "multipass", "rheology", "rigid_ground", "terrain")}
    wheel, soil = package.wheels.MER, package.soils.get("dry_sand")
    terrain, interface = sub["terrain"], sub["interface"]
    flat = terrain.Terrain(terrain.FlatSurface(0.0), soil)
    ruts = terrain.DeformableTerrain(terrain.FlatSurface(0.0), soil, (-1.0, 3.0), (-1.0, 1.0), 0.02,
                                     sub["multipass"].RepetitiveLoading(2e7, 5e8), 0.3, 1600.0, 0.0)
    lat = sub["lateral"].LateralSoil(soil.K, 1600 * 3.71)
    k = 6
    z = np.array([0.010, 0.012, 0.011, 0.009, 0.013, 0.0105])
    x = np.array([0.5, 0.5, 0.0, 0.0, -0.5, -0.5])
    y = np.array([0.3, -0.3, 0.3, -0.3, 0.3, -0.3])
    P = np.column_stack([x, y, wheel.radius - z])
    R = np.tile(np.eye(3), (k, 1, 1))
    V = np.tile([0.05, 0.002, 0.0], (k, 1))
    W = np.tile([0.0, 0.05 / wheel.radius / 0.8, 0.0], (k, 1))
    # the contact that makes the ruts: steady shear (a baseline from before the transient shear has only that)
    steady = {"transient_shear": False} if "transient_shear" in inspect.signature(
        interface.SoftSoilContact).parameters else {}
    plain = interface.SoftSoilContact(wheel, None, 300.0, 1e-3, 0.0, **steady)
    for x0 in np.arange(-0.45, 0.31, 0.1):          # ruts under the middle and rear wheels
        for y0 in (0.3, -0.3):
            plain.record_pass(interface.WheelState([x0, y0, wheel.radius - 0.012], np.eye(3), [0.05, 0, 0],
                                                   [0, 0.4, 0]), ruts, 0.12)
    P_ruts = P.copy()
    P_ruts[:, 2] -= ruts.rut_depth(x, y)            # same sinkage below the rutted surface
    # fit_to_bekker is in terra.rheology_fit (in terra.rheology in a baseline from before the split)
    fitting = sub["rheology"] if hasattr(sub["rheology"], "fit_to_bekker") else \
        importlib.import_module(f"{package.__name__}.rheology_fit")
    fit = fitting.fit_to_bekker(soil, wheel.width, (0.002, 0.05), 2e8, 1e-2)
    soft, rheological = interface.SoftSoilContact, interface.RheologicalContact
    cases = {
        "SoftSoilContact, flat, no side force": (soft(wheel, None, 2000.0, 5e-3, 0.0), flat, P),
        "SoftSoilContact, flat, side force": (soft(wheel, lat, 2000.0, 5e-3, 0.0), flat, P),
        "SoftSoilContact, ruts, side force": (soft(wheel, lat, 2000.0, 5e-3, 0.0), ruts, P_ruts),
        "RheologicalContact, flat, side force": (rheological(wheel, fit.soil, lat, 5e-3, 0.0), flat, P),
        "RheologicalContact, ruts, side force": (rheological(wheel, fit.soil, lat, 5e-3, 0.0), ruts, P_ruts),
        "RigidGroundContact, flat": (interface.RigidGroundContact(wheel.radius, wheel.width, 1e6, 1e3,
                                                                  sub["rigid_ground"].SURFACES["dry_cobblestone"],
                                                                  5e-3), flat, P),
    }
    return cases, R, V, W


def against_baseline(rev: str, alternations: int) -> None:
    """evaluate_many of the present terra against terra at ``rev``, the same cases, timed alternately."""
    terra_old, _, _ = baseline_packages.load(rev)
    new, R, V, W = build_cases(terra)
    old, _, _, _ = build_cases(terra_old)
    print(f"\nevaluate_many, six wheels, against terra at {rev} ({alternations} alternations of 50 calls, best of "
          f"each side, CPU time)")
    for name, (model, terrain, P) in new.items():
        model_old, terrain_old, _ = old[name]
        S = steady_states(model, terrain, P, R, V, W)
        # a baseline from before a contact state was added: its states are the first ones of the present layout
        S_old = S[:, :model_old.n_states]
        f_new = model.evaluate_many(0.0, P, R, V, W, S, terrain)
        f_old = model_old.evaluate_many(0.0, P, R, V, W, S_old, terrain_old)
        diff = max(float(np.max(np.abs(a - b)) / max(np.max(np.abs(b)), 1e-300)) for a, b in zip(f_new[:2], f_old[:2]))
        best_new = best_old = np.inf
        for _ in range(alternations):
            best_old = min(best_old, cpu_us(lambda: model_old.evaluate_many(0.0, P, R, V, W, S_old, terrain_old), 50,
                                            1))
            best_new = min(best_new, cpu_us(lambda: model.evaluate_many(0.0, P, R, V, W, S, terrain), 50, 1))
        note = "" if model_old.n_states == model.n_states else \
            f"; {model_old.n_states} instead of {model.n_states} states per wheel, other laws"
        print(f"{name:40s} {best_old:8.1f} us at {rev} -> {best_new:8.1f} us now: {best_old / best_new:4.2f}x "
              f"(forces differ by {diff:.1e} relative{note})")


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--baseline", default=BASELINE_REV, help="git revision of the baseline terra")
    parser.add_argument("--alternations", type=int, default=20)
    args = parser.parse_args(argv)
    cases, R, V, W = build_cases(terra)
    k = len(R)
    print(f"{'six wheels':40s} {'evaluate_many':>14s} {'6 x evaluate':>13s} {'public loop':>12s}   speed-up")
    for name, (model, terrain, P) in cases.items():
        S = steady_states(model, terrain, P, R, V, W)
        states = [WheelState(P[j], R[j], V[j], W[j]) for j in range(k)]
        many = cpu_us(lambda: model.evaluate_many(0.0, P, R, V, W, S, terrain))
        single = cpu_us(lambda: [model.evaluate(0.0, s, S[0], terrain) for s in states], number=100)
        line = f"{name:40s} {many:11.1f} us {single:10.1f} us"
        if isinstance(model, SoftSoilContact) and model.lateral is not None:
            loop = cpu_us(lambda: per_wheel_public_loop(model, terrain, P, R, V, W), number=50)
            f, _, _, out = model.evaluate_many(0.0, P, R, V, W, S, terrain)
            ref = per_wheel_public_loop(model, terrain, P, R, V, W)
            ref_fz = np.array([np.ravel(r_)[0] for r_, *_ in ref])
            err = float(np.max(np.abs(out.normal_force - ref_fz) / np.abs(ref_fz)))
            line += f" {loop:9.1f} us   {single / many:4.1f}x vs 6 evaluate, {loop / many:4.1f}x vs loop " \
                    f"(normal force agrees to {err:.1e})"
        else:
            line += f" {'':12s}   {single / many:4.1f}x vs 6 evaluate"
        print(line, flush=True)
    against_baseline(args.baseline, args.alternations)


if __name__ == "__main__":
    main()
