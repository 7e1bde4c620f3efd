#!/usr/bin/env bash
# Regenerates the bundled on-ramp (sumo_nets/onramp) with `densemerge net`: a
# 3-lane motorway (3.5 m lanes, 20 m/s limit), an on-ramp joining at 15° into
# a 250 m acceleration lane on the right that ends, and onramp.rou.xml:
# congested demand of 2,000 veh/h on every main lane, 10 % trucks of 12 m,
# cars' desired speed 6 m/s, and onramp-eidm.rou.xml, the same demand with
# SUMO's EIDM car following (the ACC model's counterpart) instead of its IDM.
# scenarios/onramp.toml runs the first; set its traffic.route_files to the
# second for EIDM traffic.
# shellcheck source=scripts/net-prelude.sh
source "$(dirname "${BASH_SOURCE[0]}")/net-prelude.sh"
DENSEMERGE_VENV="$root/.venv" "$bin" net --out "$tmp/onramp" --name onramp --lanes 3 --ending right \
    --merge-zone 250 --lane-width 3.5 --speed-limit 20 --ramp-angle 15 --ramp-length 150 --approach 400 --exit 400 \
    --demand 2000 --truck-share 0.1 --demand-speed 6
DENSEMERGE_VENV="$root/.venv" "$bin" net --out "$tmp/eidm" --name onramp --lanes 3 --ending right \
    --merge-zone 250 --lane-width 3.5 --speed-limit 20 --ramp-angle 15 --ramp-length 150 --approach 400 --exit 400 \
    --demand 2000 --truck-share 0.1 --demand-speed 6 --demand-car-following eidm
mkdir -p "$root/sumo_nets/onramp"
cp "$tmp/onramp/onramp".{nod,edg,con,net,rou}.xml "$tmp/onramp/onramp.sumocfg" "$root/sumo_nets/onramp/"
cp "$tmp/eidm/onramp.rou.xml" "$root/sumo_nets/onramp/onramp-eidm.rou.xml"
echo "onramp-net: wrote $root/sumo_nets/onramp"
