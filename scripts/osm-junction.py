#!/usr/bin/env python3
"""Writes sumo_nets/osm-junction/junction.osm.xml: a motorway junction drawn by
the project in OpenStreetMap's XML schema (nodes with lat/lon, ways with OSM
tags), for netconvert's OSM importer (scripts/osm-junction-net.sh). It is not
map data: it has what an import of a real junction brings (a curved three-lane
motorway, a straight on-ramp and a cloverleaf loop ramp as motorway_link, a
crossing road with sidewalks, a footway and a cycleway beside the motorway).

    python3 scripts/osm-junction.py [OUT]
"""
import math
import sys

LAT0, LON0 = 50.0, 8.0
MOTORWAY_RADIUS_M = 3000.0


def lat_lon(x, y):
    """Local metres east/north of (LAT0, LON0) to WGS84 degrees."""
    return LAT0 + y / 111320.0, LON0 + x / (111320.0 * math.cos(math.radians(LAT0)))


class Osm:
    def __init__(self):
        self.nodes, self.ways = [], []

    def node(self, x, y):
        self.nodes.append((len(self.nodes) + 1, x, y))
        return len(self.nodes)

    def way(self, nodes, **tags):
        self.ways.append((nodes, tags))

    def xml(self):
        out = ['<?xml version="1.0" encoding="UTF-8"?>',
               '<osm version="0.6" generator="densemerge scripts/osm-junction.py">']
        for i, x, y in self.nodes:
            la, lo = lat_lon(x, y)
            out.append(f'  <node id="{i}" version="1" lat="{la:.7f}" lon="{lo:.7f}"/>')
        for k, (nodes, tags) in enumerate(self.ways, start=1):
            out.append(f'  <way id="{k}" version="1">')
            out += [f'    <nd ref="{n}"/>' for n in nodes]
            out += [f'    <tag k="{a.replace("_", ":") if a.startswith("cycleway_") else a}" v="{b}"/>'
                    for a, b in tags.items()]
            out.append("  </way>")
        out.append("</osm>")
        return "\n".join(out) + "\n"


def motorway_point(x):
    """The motorway's centre line, bending left with MOTORWAY_RADIUS_M: (x, y, heading)."""
    return x, x * x / (2.0 * MOTORWAY_RADIUS_M), math.atan(x / MOTORWAY_RADIUS_M)


def local(origin, heading, u, v):
    """The point u metres along and v metres left of a pose."""
    ox, oy = origin
    c, s = math.cos(heading), math.sin(heading)
    return ox + u * c - v * s, oy + u * s + v * c


def main(out):
    osm = Osm()
    motorway = dict(highway="motorway", lanes="3", oneway="yes", maxspeed="100")
    link = dict(highway="motorway_link", lanes="1", oneway="yes")
    # The motorway, a node every 100 m; the ramps join at x = 0 and x = 1000.
    xs = list(range(-1500, 2600, 100))
    ids = {x: osm.node(*motorway_point(x)[:2]) for x in xs}
    for a, b in ((-1500, 0), (0, 1000), (1000, 2500)):
        osm.way([ids[x] for x in xs if a <= x <= b], **motorway)
    # Straight on-ramp: 600 m from a rural road, joining at 8 degrees.
    x0, y0, h0 = motorway_point(0)
    ramp = [osm.node(*local((x0, y0), h0, -u, -v)) for u, v in
            ((700, 160), (500, 95), (300, 42), (150, 16), (60, 5))]
    osm.way(ramp + [ids[0]], maxspeed="80", **link)
    osm.way([osm.node(*local((x0, y0), h0, -900, -400)), ramp[0]],
            highway="tertiary", maxspeed="70", sidewalk="both", cycleway="lane")
    # Cloverleaf loop into the junction at x = 1000: a crossing road passes
    # under the motorway 150 m upstream; southbound traffic leaves it and turns
    # 270 degrees right (radius 50 m) into a 120 m straight beside the motorway.
    x1, y1, h1 = motorway_point(1000)
    r = 50.0
    straight_start_u = -120.0
    centre_u, centre_v = straight_start_u, -8.0 - r
    cross_u = centre_u + r
    road_n = osm.node(*local((x1, y1), h1, cross_u, 200))
    road_split = osm.node(*local((x1, y1), h1, cross_u, centre_v))
    road_s = osm.node(*local((x1, y1), h1, cross_u, -350))
    urban = dict(highway="secondary", lanes="2", maxspeed="50", sidewalk="both")
    osm.way([road_n, road_split], **urban)
    osm.way([road_split, road_s], **urban)
    loop = [road_split]
    for k in range(1, 27):
        a = math.radians(-10.0 * k)
        loop.append(osm.node(*local((x1, y1), h1, centre_u + r * math.cos(a), centre_v + r * math.sin(a))))
    loop.append(osm.node(*local((x1, y1), h1, -40, -4)))
    osm.way(loop + [ids[1000]], maxspeed="40", **link)
    # A footway and a cycleway along the motorway, 30 m and 36 m to its right.
    for offset, kind in ((-30.0, "footway"), (-36.0, "cycleway")):
        path = [osm.node(*local(motorway_point(x)[:2], motorway_point(x)[2], 0, offset)) for x in xs]
        osm.way(path, highway=kind)
    with open(out, "w", encoding="utf-8") as f:
        f.write(osm.xml())


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "sumo_nets/osm-junction/junction.osm.xml")
