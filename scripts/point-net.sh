#!/usr/bin/env bash
# Regenerates the bundled point merge (sumo_nets/point) with `densemerge net`:
# one main lane (3.7 m), an on-ramp joining at 30° into a 60 m merge zone that
# ends — the nearest this project's lateral merge comes to the published C-IDM
# world's point merge (Bouton et al., ITSC 2019). scenarios/cidm-point.toml and
# scenarios/cross-model.toml run it, the ego departing on the ramp.
# shellcheck source=scripts/net-prelude.sh
source "$(dirname "${BASH_SOURCE[0]}")/net-prelude.sh"
DENSEMERGE_VENV="$root/.venv" "$bin" net --out "$tmp/point" --name point --lanes 1 --ending right \
    --merge-zone 60 --ramp-angle 30 --ramp-length 120 --approach 1000 --exit 1000 --ego-on-ramp
mkdir -p "$root/sumo_nets/point"
cp "$tmp/point/point".{nod,edg,con,net}.xml "$tmp/point/point.sumocfg" "$root/sumo_nets/point/"
echo "point-net: wrote $root/sumo_nets/point"
