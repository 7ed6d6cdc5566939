"""The report's method texts: section 3.3 (the dynamic analysis that ran), the damping, the cover's
reduction of Phi, and section 6 (the limitations of the analysis and the bridge model)."""

from __future__ import annotations

import numpy as np

from eurocheck.solver import modal_moving_load


def solver_text(result) -> str:
    """Section 3.3: the dynamic analysis that ran."""
    step = f"step {1e3 * result.trains[0].sweep.time_step:.3f} ms"
    if result.case.method == "ttbi":
        return _ttbi_solver_text(result.case)
    shapes = "a simple span's sines as Hermite cubics, " if result.bridge.beam is not None else ""
    return (
        f"Moving constant axle loads, modal superposition over piecewise-cubic mode shapes ({shapes}{result.bridge.modal.shapes.breakpoints.size - 1} "
        "pieces). While every axle stays on one piece the modal force is a cubic in time and the modal equation is solved exactly "
        "(cubic particular solution plus free vibration); the solution is carried from one axle-breakpoint crossing to the next and "
        f"sampled on a uniform grid ({step}, {modal_moving_load.SAMPLES_PER_PERIOD} samples per period of the highest frequency), "
        f"exact at the samples. Between samples within {100 * modal_moving_load.CANDIDATE_MARGIN:g} % of the maximum whose slopes "
        "change sign the crest is solved exactly (Newton's method on the exact derivative, split where an axle crosses a kink of a "
        "shape, such as a support); the free vibration after the last axle is followed until a bound on it falls below the maximum."
    )


def _ttbi_solver_text(case) -> str:
    """Section 3.3 for a coupled run: the vertical-plane model or the 3D one."""
    integration = "integrated by Zhai's explicit two-step method (1996), the bridge's modes by their exact solution over each step. "
    if case.ttbi.model == "3d":
        return (
            "Coupled train-track-bridge interaction in three dimensions: the bridge by its modes at each of the two rails (vertical, and "
            "lateral and torsional where the bridge model has them); every vehicle as rigid carbodies and bogies (lateral, vertical, roll, pitch, yaw) and wheelsets (lateral, "
            "vertical, roll, yaw) joined by primary and secondary suspensions in three directions; at each wheel the contact geometry "
            "tabulated from the wheel and rail profiles against the wheelset's lateral shift (tread and flange), Hertz's one-sided normal "
            f"force and Kalker's linear creep forces with Shen-Hedrick-Elkins saturation; {integration}"
            "Per wheel, Q and Y low-pass filtered at 20 Hz (4th-order Butterworth, zero phase) before the unloading 1 − Q/Q0 and the "
            "Nadal quotient Y/Q are formed; per wheelset the sum of guiding forces with its 2 m sliding mean; carbody accelerations "
            "band-passed 0.4-4 Hz; maxima while the wheel, the wheelset or the bogie is over the deck; deck maxima over the whole passage."
        )
    return (
        "Coupled train-track-bridge interaction in the vertical plane: the bridge by its modes, every vehicle as rigid carbodies "
        "and bogies (bounce, pitch) and wheelsets (bounce) joined by linear primary and secondary suspensions (a sprung-mass vehicle: "
        f"one mass on one spring and damper), Hertzian one-sided (or rigid) wheel-rail contact, {integration}Wheel forces low-pass filtered at "
        "20 Hz (4th-order Butterworth, zero phase) for the unloading 1 − Q/Q0; carbody accelerations above the bogies band-passed "
        "0.4-4 Hz; both maxima taken while the wheel or the bogie is over the deck; deck maxima over the whole passage."
    )


#: Section 6: what the bridge model leaves out, by bridge type.
_BRIDGE_LIMITATIONS = {
    "simply_supported": ("Uniform simply supported Euler-Bernoulli beam (torsion, where given, St Venant's without warping); no shear "
                         "deformation, rotary inertia or track-structure interaction."),
    "continuous": "Euler-Bernoulli beam of cubic finite elements; no shear deformation, rotary inertia or track-structure interaction.",
    "modal": "The bridge is the imported modes or reduced model as given: what the model that produced them leaves out, they leave out.",
}


def limitations(case) -> list[str]:
    """Section 6: what the analysis that ran leaves out (its method, its model, its bridge)."""
    if case.method != "ttbi":
        dynamics = ("Moving constant loads: no vehicle-bridge interaction other than the additional damping of EN 1991-2 6.4.6.3.1(4) "
                    "where Table 6.6 damping is used; no track irregularities.")  # fmt: skip
    elif case.ttbi.model == "3d":
        dynamics = ("3D coupled analysis: rigid bodies without a longitudinal freedom, and linear suspensions (no friction damping, bump "
                    "stops or nonlinear dampers: a freight car's friction wedges enter as a linear equivalent damping); one wheel-rail pair "
                    "for every wheel; straight track or one constant curve with cant over the whole model.")  # fmt: skip
    else:
        dynamics = ("Vertical-plane coupled analysis: one averaged rail, vehicles in bounce and pitch; no lateral, roll or yaw dynamics, "
                    "so the Nadal quotient, the guiding forces and the lateral responses are not computed.")  # fmt: skip
    bridge = _BRIDGE_LIMITATIONS.get(case.bridge_type)
    checked = "Deck twist, end rotations and comfort (EN 1990 A2.4.4.3) are checked only where the rule sets above list them."
    return [dynamics, *([bridge] if bridge else []), checked]


def damping_text(result) -> str:
    z = result.bridge.damping_ratios
    if np.ptp(z) == 0:
        return f"ζ = {100 * z[0]:.3f} % for every mode: {result.damping.source}."
    return f"ζ = {100 * z.min():.3f} % to {100 * z.max():.3f} % by mode: {result.damping.source}."


def cover_text(case) -> str:
    if case.cover_depth is None or case.cover_depth <= 1.0:
        return ""
    return f", reduced for {case.cover_depth:.2f} m of cover (EN 1991-2 6.4.5.2(4))"
