"""The [ttbi] table of bridge.toml: track model, contact, irregularity and the vehicles.

Split out of the loader's `_resolve`: for analysis.method = 'ttbi' it checks the track and contact
against [track], reads a measured profile, builds the vehicle models of the trains and records
every value (and every default) for the report.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from eurocheck.config import schema
from eurocheck.config.input_context import InputContext
from eurocheck.config.magnitudes import bounded_quantities
from eurocheck.config.train_inputs import TrainSet
from eurocheck.config.wheel_rail_inputs import resolve_wheel_rail
from eurocheck.errors import InputError, Problem
from eurocheck.io.csv_table import Column, positions_problem, read_table
from eurocheck.trains.hslm import HSLM_A_NAMES
from eurocheck.ttbi.catalogue import VEHICLE_NAMES, vehicle_train
from eurocheck.ttbi.custom_cars import custom_car_3d
from eurocheck.ttbi.irregularity import PROFILE_CLASSES, file_sigma, measured_taper
from eurocheck.ttbi.track import BALLAST_LATERAL_C, BALLAST_LATERAL_K
from eurocheck.ttbi.track_keys import PRESET_SOURCES, user_track
from eurocheck.ttbi.vehicles import conventional_cars, sprung_mass_train
from eurocheck.units import LENGTH, format_quantity

_TRACK_NOTES = {
    "none": "wheels on the deck line, rigid ground before and after the deck",
    "ballasted": "rail on pads, sleepers, ballast and sub-ballast at 0.6 m (Zhai, Wang & Lin 2004)",
    "ballastless": "rail on fasteners at 0.588 m on the slab, the slab on the deck or on the subgrade (D5.1)",
}


#: the 3D model's tracks where its note differs (eurocheck.ttbi.track3d)
_TRACK_NOTES_3D = {
    "none": "two rails rigid on the deck, rigid ground before and after the deck",
    "ballastless": "two rails, each on vertical and lateral fasteners at 0.588 m on the slab (D5.1): on the deck the slab moves with it, off it the slab rests on the subgrade (laterally rigid ground [assumed])",
    "ballasted": (
        "two rails, each on vertical pads (Zhai, Wang & Lin 2004) and lateral fasteners "
        f"({PRESET_SOURCES['ballasted']['lateral_pad_stiffness']}; {PRESET_SOURCES['ballasted']['lateral_pad_damping']}), "
        f"the rails' lateral bending {PRESET_SOURCES['ballasted']['rail_lateral_bending_stiffness']}, "
        "on sleepers at 0.6 m, each sleeper rigid in bounce, roll and sway, on a ballast block under each rail seat and the sub-ballast; the sleeper's lateral support by the ballast "
        f"{BALLAST_LATERAL_K / 1e6:g} MN/m and {BALLAST_LATERAL_C / 1e3:g} kN s/m per sleeper [assumed: no source found; a [ttbi.track] table on the 'ballasted' preset "
        "sets them: ballast_lateral_stiffness_per_support, ballast_lateral_damping_per_support]"
    ),
}


#: the lower end of ttbi.curve_radius's range (schema.TTBI): the 3D model's curves [m]
_TTBI_CURVE_MIN = dict(bounded_quantities(schema.TTBI))["curve_radius"].low_si

_MODEL_NOTES = {
    "vertical": "vertical plane: one averaged rail, vehicles in bounce and pitch",
    "3d": "two rails; vehicles in lateral, vertical, roll, pitch and yaw; wheel-rail contact with creep ([ttbi.wheel_rail])",
}
#: the catalogue's vehicles with 3D data, named in the message that refuses a vertical-plane one
_VEHICLES_3D = "HSLM-A1 ... HSLM-A10, Gondola-18-100-empty-23"


@dataclass(frozen=True)
class Ttbi:
    ttbi: schema.TTBI | None
    vehicles: tuple
    measured_profile: tuple | None
    wheel_rail: object | None = None  # eurocheck.ttbi.model3d.WheelRailSpec for model = "3d"
    measured_rails: object | None = None  # eurocheck.ttbi.rail_irregularity.RailProfiles from ttbi.profile_file, for model = "3d"


def resolve_ttbi(ctx: InputContext, model: schema.BridgeInput, train_set: TrainSet) -> Ttbi:
    """The [ttbi] table for method = 'ttbi' (its defaults if absent); a problem for any other method."""
    ttbi = model.ttbi
    if model.analysis.method != "ttbi":
        if ttbi is not None:
            ctx.problem("ttbi", "a [ttbi] table only with analysis.method = 'ttbi'", "[ttbi] with method = 'moving_load'")
        return Ttbi(ttbi, (), None)
    ttbi = ttbi if ttbi is not None else schema.TTBI()
    ctx.record("ttbi.model", ttbi.model, "model" not in ctx.raw.get("ttbi", {}), _MODEL_NOTES[ttbi.model])
    ttbi = _resolve_track(ctx, ttbi, model.track.type)
    measured_profile, measured_rails = _resolve_irregularity(ctx, ttbi)
    named = _named_vehicles(ctx, model.trains, train_set)
    sprung = _sprung_mass_vehicles(ctx, ttbi, train_set)
    cars = _car_vehicles(ctx, ttbi, train_set)
    wheel_rail = None
    if ttbi.model == "3d":
        _check_3d(ctx, ttbi, named, sprung, train_set.use)
        wheel_rail = resolve_wheel_rail(ctx, ttbi)
    elif ttbi.wheel_rail is not None:
        ctx.problem("ttbi.wheel_rail", "a [ttbi.wheel_rail] table only with ttbi.model = '3d' (the vertical-plane model has no wheel-rail geometry)", "[ttbi.wheel_rail] with model = 'vertical'")
    ttbi = _resolve_curve(ctx, ttbi, model.line)
    _resolve_critical_speed(ctx, ttbi)
    given_bridge = "bridge" in ctx.raw.get("ttbi", {})
    ctx.record("ttbi.bridge", ttbi.bridge, not given_bridge, "the bridge's modes respond to the train" if ttbi.bridge == "flexible" else
               "the bridge held rigid (every mode shape zero): the baseline of the bridge's influence; its deck responses are not computed")
    return Ttbi(ttbi, tuple(named + sprung + cars), measured_profile, wheel_rail, measured_rails)


def _resolve_critical_speed(ctx: InputContext, ttbi: schema.TTBI) -> None:
    """ttbi.critical_speed: only with model = '3d'; recorded there, searched or not."""
    given = "critical_speed" in ctx.raw.get("ttbi", {})
    if ttbi.model != "3d":
        if ttbi.critical_speed:
            ctx.problem("ttbi.critical_speed", "a critical-speed search only with ttbi.model = '3d' (the vertical-plane vehicles have no lateral freedom to hunt)", "critical_speed = true with model = 'vertical'")
        return
    what = (
        "each vehicle train's linear critical speed (hunting) on straight track is searched (eurocheck/ttbi/hunting.py)"
        if ttbi.critical_speed
        else "not searched (true searches each vehicle train's linear critical speed: one eigenvalue problem of its lateral model per sampled speed)"
    )
    ctx.record("ttbi.critical_speed", "true" if ttbi.critical_speed else "false", not given, what)


def _resolve_curve(ctx: InputContext, ttbi: schema.TTBI, line: schema.Line) -> schema.TTBI:
    """ttbi.curve_radius, curve_direction and cant: only with model = '3d', cant and direction only
    on a curve; recorded (straight track as the default) for model = '3d'. Without curve_radius the
    3D model runs the line's curve (line.radius with line.cant) where the line has one: the bridge
    stands in that curve, and its running safety is checked there."""
    given = ctx.raw.get("ttbi", {})
    straight = ttbi.curve_radius == "straight"
    if ttbi.curve_radius is None and line.radius is not None and ttbi.model == "3d":
        return _line_curve(ctx, ttbi, line)
    if ttbi.curve_radius is None or straight:
        for key in ("cant", "curve_direction"):
            if key in given:
                ctx.problem(f"ttbi.{key}", f"ttbi.{key} only with a curve: ttbi.curve_radius, or line.radius with model = '3d' (a straight track has no {'cant' if key == 'cant' else 'direction'})", f"{key} without a curve")
        if line.radius is None:
            note = "no curve"
        elif ttbi.model != "3d":
            note = f"line.radius {line.radius:g} m is not applied to the TTBI: the vertical-plane model has no lateral freedom to carry the centrifugal force or the cant (model = '3d' runs the line's curve)"
        else:
            note = f"straight track, as asked: line.radius {line.radius:g} m is not run by the TTBI"
        if ttbi.model == "3d" or line.radius is not None or straight:
            ctx.record("ttbi.curve_radius", "straight", not straight, note)
        return ttbi.model_copy(update={"curve_radius": None}) if straight else ttbi
    if ttbi.model != "3d":
        ctx.problem("ttbi.curve_radius", "a curve only with ttbi.model = '3d' (the vertical-plane model has no lateral freedom to carry the centrifugal force or the cant)", f"curve_radius = {ttbi.curve_radius:g} m with model = 'vertical'")
        return ttbi
    from_line = "" if line.radius is None else f"; it replaces line.radius {line.radius:g} m in the TTBI"
    ctx.record("ttbi.curve_radius", f"{ttbi.curve_radius:g} m", False, "constant over the whole model, on and off the bridge (quasi-static curving in the track-following frame)" + from_line)
    _record_curve_side(ctx, ttbi, "the outer rail's height over the inner one across the rail-centre distance" + ("; none given: no cant" if ttbi.cant is None else ""))
    return ttbi


def _line_curve(ctx: InputContext, ttbi: schema.TTBI, line: schema.Line) -> schema.TTBI:
    """model = '3d' without ttbi.curve_radius on a curved line: the line's radius, and its cant
    unless ttbi.cant is given."""
    if line.radius < _TTBI_CURVE_MIN:
        ctx.problem("line.radius", f"at least {_TTBI_CURVE_MIN:g} m for the 3D TTBI, which runs the line's curve (or set ttbi.curve_radius, \"straight\" for straight track)", f"{line.radius:g} m")
        return ttbi
    cant_given = "cant" in ctx.raw.get("ttbi", {})
    cant = ttbi.cant if cant_given else line.cant
    ttbi = ttbi.model_copy(update={"curve_radius": line.radius, "cant": cant})
    ctx.record("ttbi.curve_radius", f"{line.radius:g} m", True, "line.radius, run by the 3D TTBI constant over the whole model, on and off the bridge (quasi-static curving in the track-following frame); ttbi.curve_radius sets another, \"straight\" none")
    cant_note = "given in [ttbi]" if cant_given else ("line.cant" if line.cant is not None else "none given (line.cant or ttbi.cant): no cant")
    _record_curve_side(ctx, ttbi, f"the outer rail's height over the inner one across the rail-centre distance; {cant_note}", cant_default=not cant_given)
    return ttbi


def _record_curve_side(ctx: InputContext, ttbi: schema.TTBI, cant_note: str, cant_default: bool | None = None) -> None:
    given = ctx.raw.get("ttbi", {})
    outer = "left" if ttbi.curve_direction == "right" else "right"
    ctx.record("ttbi.curve_direction", ttbi.curve_direction, "curve_direction" not in given, f"the {outer} rail is the outer (raised) one")
    cant = ttbi.cant if ttbi.cant is not None else 0.0
    ctx.record("ttbi.cant", f"{cant * 1e3:g} mm", ttbi.cant is None if cant_default is None else cant_default, cant_note)


def _check_3d(ctx: InputContext, ttbi: schema.TTBI, named: list, sprung: list, use: list) -> None:
    """What model = '3d' cannot run: rigid contact, vertical-plane vehicles."""
    if ttbi.contact == "rigid":
        ctx.problem("ttbi.contact", "'hertz' with model = '3d' (Hertz normal and creep forces at each wheel; rigid contact is the vertical model's validation case)", "'rigid'")
    for vehicle, train_name in zip(named, dict.fromkeys(use)):
        if vehicle is not None and not _is_3d(vehicle):
            ctx.problem(f"trains.use[{use.index(train_name)}]", f"a train with 3D vehicle data for model = '3d' ({_VEHICLES_3D}, or [[ttbi.cars]] with the 3D keys)", f"{train_name!r}, a vertical-plane vehicle (bounce and pitch only)")
    for i, _ in enumerate(sprung):
        ctx.problem(f"ttbi.vehicles[{i}]", f"3D vehicles for model = '3d' ({_VEHICLES_3D}, or [[ttbi.cars]] with the 3D keys)", "a sprung-mass train (vertical only, no wheelset)")
    cars_3d = ", ".join(schema.CUSTOM_CAR_3D_KEYS)
    for i, custom in enumerate(ttbi.cars):
        if custom_car_3d(custom) is None:
            ctx.problem(f"ttbi.cars[{i}]", f"a 3D car for model = '3d': the keys {cars_3d}", f"{custom.name!r}, a vertical-plane car (none of them)")


def _is_3d(vehicle) -> bool:
    """Every wheelset sways: the vehicle carries its lateral data."""
    return all(vehicle.bodies[w].lateral for w in vehicle.wheels)


def _resolve_track(ctx: InputContext, ttbi: schema.TTBI, track_type_of_track: str) -> schema.TTBI:
    """ttbi.track (a preset or a [ttbi.track] table) and ttbi.contact, checked against [track]."""
    given_ttbi = ctx.raw.get("ttbi", {})
    if isinstance(ttbi.track, schema.TrackInput):
        resolve_user_track(ctx.name, ttbi, track_type_of_track, ctx.record, ctx.problems)
        ttbi = ttbi.model_copy(update={"track": ttbi.track.model_copy(update={"preset": ttbi.track.preset or track_type_of_track})})
        track_type = ttbi.track.preset
    else:
        note = _TRACK_NOTES_3D.get(ttbi.track, _TRACK_NOTES[ttbi.track]) if ttbi.model == "3d" else _TRACK_NOTES[ttbi.track]
        ctx.record("ttbi.track", ttbi.track, "track" not in given_ttbi, note)
        track_type = ttbi.track
    if track_type != "none" and ttbi.contact == "rigid":
        ctx.problem("ttbi.contact", "'hertz' on a ballasted or ballastless track (rigid contact is for track = 'none')", "'rigid'")
    if track_type != "none" and track_type != track_type_of_track:
        if isinstance(ttbi.track, schema.TrackInput):
            ctx.problem("ttbi.track.preset", f"the track type of [track] ('{track_type_of_track}')", repr(track_type))
        else:
            ctx.problem("ttbi.track", f"the track type of [track] ('{track_type_of_track}') or 'none'", repr(track_type))
    ctx.record("ttbi.contact", ttbi.contact, "contact" not in given_ttbi, "Hertz, one-sided (a wheel may lift off)" if ttbi.contact == "hertz" else "rigid: the wheel follows the rail (validation)")
    return ttbi


def _resolve_irregularity(ctx: InputContext, ttbi: schema.TTBI) -> tuple:
    """ttbi.irregularity with its profile file, realisations and seed, and ttbi.approach: the
    measured profile (x, r) of the vertical-plane model and the measured RailProfiles of the 3D
    model (None where not given or not read)."""
    given_ttbi = ctx.raw.get("ttbi", {})
    measured_profile = measured_rails = None
    if ttbi.irregularity not in ("none", "file") and ttbi.irregularity not in PROFILE_CLASSES:
        ctx.problem("ttbi.irregularity", f"'none', 'file' (ttbi.profile_file) or a profile class ({', '.join(PROFILE_CLASSES)})", repr(ttbi.irregularity))
    if (ttbi.irregularity == "file") != (ttbi.profile_file is not None):
        ctx.problem("ttbi.profile_file", "a profile file exactly when irregularity = 'file'", f"irregularity = {ttbi.irregularity!r}, profile_file = {ttbi.profile_file!r}")
    elif ttbi.profile_file is not None and ttbi.model == "3d":
        measured_rails = _read_rail_profiles(ctx, ttbi.profile_file)
    elif ttbi.profile_file is not None:
        measured_profile = _read_profile(ctx, ttbi.profile_file)
    ctx.record("ttbi.irregularity", ttbi.irregularity, "irregularity" not in given_ttbi, PROFILE_CLASSES[ttbi.irregularity].source if ttbi.irregularity in PROFILE_CLASSES else ("level track" if ttbi.irregularity == "none" else "measured"))
    if ttbi.irregularity in PROFILE_CLASSES:
        ctx.record("ttbi.realisations", str(ttbi.realisations), "realisations" not in given_ttbi, "random profiles per train and speed; the maxima are over all of them")
        ctx.record("ttbi.seed", str(ttbi.seed), "seed" not in given_ttbi, "realisation k uses seed + k")
    ctx.record("ttbi.approach", format_quantity(ttbi.approach, "m", 4), "approach" not in given_ttbi, "track before the deck and after it, on which every vehicle starts and ends")
    return measured_profile, measured_rails


def _read_profile(ctx: InputContext, profile_file: str) -> tuple | None:
    profile_path = ctx.path.parent / profile_file
    ctx.input_files.append(profile_path.resolve())
    try:
        optional = [Column(name, LENGTH, required=False) for name in ("r", "z_left", "z_right")]
        table = read_table(profile_path, [Column("x", LENGTH), *optional], "ttbi.profile_file")
        x = table.columns["x"]
        problem = positions_problem(x, profile_path, "ttbi.profile_file")
        if problem is not None:
            ctx.problems.append(problem)
        per_rail = "r" not in table.columns and {"z_left", "z_right"} <= set(table.columns)
        if "r" not in table.columns and not per_rail:
            raise InputError([Problem(str(profile_path), "ttbi.profile_file", "a column 'r [m]', or 'z_left [m]' and 'z_right [m]' (per rail; the vertical-plane model runs on their mean)", "neither")])
        r = 0.5 * (table.columns["z_left"] + table.columns["z_right"]) if per_rail else table.columns["r"]
        if problem is None:
            sigma = file_sigma(x, r)
            ctx.record(
                "ttbi.profile_file", profile_file, False,
                f"measured profile{' per rail (level: their mean)' if per_rail else ''}, {x[0]:g} m to {x[-1]:g} m from the deck's start "
                f"(zero outside, each end tapered to zero over {measured_taper(x[0], x[-1]):.3g} m); sigma in 3-25 m over the file: "
                + (f"level {1e3 * sigma:.2f} mm" if np.isfinite(sigma) else "not measured (the file is under 75 m)"),
            )  # fmt: skip
        return (x, r)
    except InputError as exc:
        ctx.problems.extend(exc.problems)
        return None


def _read_rail_profiles(ctx: InputContext, profile_file: str):
    """ttbi.profile_file per rail for the 3D model (rail_irregularity.read_rail_profiles: x,
    z_left, z_right and optionally y_left, y_right), recorded with its length and sigmas; None
    with the file's problems."""
    from eurocheck.ttbi.rail_irregularity import read_rail_profiles

    path = ctx.path.parent / profile_file
    ctx.input_files.append(path.resolve())
    try:
        rails = read_rail_profiles(path).realisations[0]
    except InputError as exc:
        ctx.problems.extend(exc.problems)
        return None
    lateral = "alignment" in {s.component for s in rails.sigmas}
    rails = dataclasses.replace(rails, sigmas=tuple(s for s in rails.sigmas if np.isfinite(s.measured)))  # (NaN: under 75 m, none measured)
    sigmas = ", ".join(f"{s.component} {1e3 * s.measured:.2f} mm" for s in rails.sigmas) or "not measured (the file is under 75 m)"
    ctx.record(
        "ttbi.profile_file", profile_file, False,
        f"measured profiles per rail, vertical{' and lateral' if lateral else ' only (no alignment or gauge: y_left, y_right absent)'}, "
        f"{rails.x[0]:g} m to {rails.x[-1]:g} m from the deck's start (zero outside, each end tapered to zero over {measured_taper(rails.x[0], rails.x[-1]):.3g} m)"
        f"; sigma in 3-25 m over the file: {sigmas}",
    )  # fmt: skip
    return rails


def _named_vehicles(ctx: InputContext, tr, train_set: TrainSet) -> list:
    """The vehicle model of every train in trains.use (None, with a problem, for axle loads only)."""
    use = train_set.use
    vehicles = []
    for train_name in dict.fromkeys(use):
        vehicle = vehicle_train(train_name)
        if vehicle is None:
            ctx.problem(f"trains.use[{use.index(train_name)}]", f"a train with a vehicle model for ttbi ({', '.join(HSLM_A_NAMES + VEHICLE_NAMES)})", f"{train_name!r}, which has axle loads only")
        vehicles.append(vehicle)
    if tr.custom or tr.files:
        key = "trains.custom" if tr.custom else "trains.files"
        ctx.problem(key, "vehicles for ttbi: named trains or [[ttbi.vehicles]] (axle loads have no suspension)", f"[[{key}]]")
    return vehicles


def _sprung_mass_vehicles(ctx: InputContext, ttbi: schema.TTBI, train_set: TrainSet) -> list:
    vehicles = []
    for i, custom in enumerate(ttbi.vehicles):
        if custom.name in train_set.seen:
            ctx.problem(f"ttbi.vehicles[{i}].name", "a train name not used by another train", repr(custom.name))
            continue
        train_set.seen.add(custom.name)
        vehicle = sprung_mass_train(custom.name, custom.sprung_mass, custom.stiffness, custom.damping, custom.unsprung_mass, custom.offsets)
        vehicles.append(vehicle)
        train_set.trains.append(vehicle.axle_train())
        ctx.record(f"ttbi.vehicles[{i}]", f"{custom.name}: {len(custom.offsets)} sprung mass(es) of {format_quantity(custom.sprung_mass / 1e3, 't', 4)}", False)
    return vehicles


def _car_vehicles(ctx: InputContext, ttbi: schema.TTBI, train_set: TrainSet) -> list:
    vehicles = []
    for i, custom in enumerate(ttbi.cars):
        if custom.name in train_set.seen:
            ctx.problem(f"ttbi.cars[{i}].name", "a train name not used by another train", repr(custom.name))
            continue
        train_set.seen.add(custom.name)
        vehicle = conventional_cars(
            custom.name, custom.cars, custom.carbody_mass, custom.carbody_pitch_inertia, custom.bogie_distance, custom.bogie_mass,
            custom.bogie_pitch_inertia, custom.wheelbase, custom.wheelset_mass, custom.primary_stiffness, custom.primary_damping,
            custom.secondary_stiffness, custom.secondary_damping, custom.car_length, custom.source, custom_car_3d(custom),
        )  # fmt: skip
        vehicles.append(vehicle)
        train_set.trains.append(vehicle.axle_train())
        ctx.record(f"ttbi.cars[{i}]", f"{custom.name}: {custom.cars} car(s), axle loads {format_quantity(vehicle.static_wheel_loads().max() / 1e3, 'kN', 4)}", False, custom.source)
    return vehicles


def resolve_user_track(name: str, ttbi: schema.TTBI, track_type: str, record, problems: list[Problem]) -> None:
    """Record every value of a [ttbi.track] table, given or the preset's default with its source,
    and the problems of the values given."""
    spec = ttbi.track
    preset = spec.preset or track_type
    record("ttbi.track.preset", preset, spec.preset is None, "user track: the preset's values wherever [ttbi.track] gives none" + (" (the [track] type)" if spec.preset is None else ""))
    model, values, track_problems = user_track(preset, spec.given(), ttbi.model == "3d")
    for value in values:
        record(f"ttbi.track.{value.key}", value.text, value.is_default, value.note)
    problems.extend(Problem(name, f"ttbi.track.{key}", expected, found) for key, expected, found in track_problems)
    if model.approach_length >= ttbi.approach:
        problems.append(Problem(name, "ttbi.track.approach_slab_length", f"shorter than ttbi.approach ({format_quantity(ttbi.approach, 'm', 4)}): every vehicle starts on the plain track", format_quantity(model.approach_length, "m", 4)))
