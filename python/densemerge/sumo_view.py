"""The road-frame view of a running SUMO simulation, read through the user's
own traci (or libsumo) connection: what ``Planner.step`` takes."""

from __future__ import annotations

from typing import Any

from ._densemerge import Car, Ego, Road

_ids: dict[str, int] = {}


def car_id(vehicle: str) -> int:
    """A stable integer id for the SUMO vehicle id ``vehicle``: the number of
    densemerge's own queue cars (``car0042`` is 42), else a number given in the
    order vehicles are first seen (from 2**29 up)."""
    if vehicle.startswith("car") and vehicle[3:].isdigit():
        return int(vehicle[3:])
    if vehicle not in _ids:
        _ids[vehicle] = (1 << 29) + len(_ids)
    return _ids[vehicle]


def sumo_view(
    traci: Any,
    ego_id: str,
    road: Road,
    *,
    ego: Ego | None = None,
) -> tuple[Ego, list[Car]]:
    """The ego and every other vehicle of the simulation in ``road``'s frame.

    ``traci`` is the ``traci`` or ``libsumo`` module (or a traci connection)
    with a simulation running; ``ego_id`` is the ego's vehicle id. SUMO
    reports a vehicle by its front bumper and navigation degrees: these are
    turned into centres and headings relative to the road. Pass ``ego`` (the
    state your loop integrates, e.g. ``Command.next_ego``) to keep it instead
    of SUMO's reading, which has no steering angle. The planner itself leaves
    out cars off the target lane or beyond its sensing range.
    """
    vehicle = traci.vehicle
    if ego is None:
        x, y = vehicle.getPosition(ego_id)
        s, d, heading = road.sumo_to_road(x, y, vehicle.getAngle(ego_id), road.ego_length_m)
        ego = Ego(s, d, heading, vehicle.getSpeed(ego_id), 0.0)
    cars = []
    for vid in vehicle.getIDList():
        if vid == ego_id:
            continue
        x, y = vehicle.getPosition(vid)
        length = vehicle.getLength(vid)
        s, d, _ = road.sumo_to_road(x, y, vehicle.getAngle(vid), length)
        cars.append(
            Car(
                car_id(vid),
                s,
                d,
                vehicle.getSpeed(vid),
                vehicle.getAcceleration(vid),
                length,
                vehicle.getWidth(vid),
            )
        )
    return ego, cars
