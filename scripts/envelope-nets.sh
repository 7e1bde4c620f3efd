#!/usr/bin/env bash
# Regenerates the envelope soak's three networks (sumo_nets/envelope/env1–3)
# with `densemerge net`: 1 main lane with the ending lane on the right and a
# 200 m zone in 3.7 m lanes; 2 main lanes, left, 100 m, 3.2 m; 3 main lanes,
# right, 300 m, 3.5 m; and env4, which only the regression tests run: 4 main
# lanes, right, 180 m, 3.3 m. Each has 2000 m of road before and after the zone
# (the 8 m/s queue travels 1920 m in the 240 s timeout) and a 20 m/s speed limit.
# The scenarios in scenarios/envelope/ are written by hand on top of them.
# shellcheck source=scripts/net-prelude.sh
source "$(dirname "${BASH_SOURCE[0]}")/net-prelude.sh"
make() { # name lanes side zone width
    DENSEMERGE_VENV="$root/.venv" "$bin" net --out "$tmp/$1" --name "$1" --lanes "$2" --ending "$3" \
        --merge-zone "$4" --lane-width "$5" --approach 2000 --exit 2000 --speed-limit 20
    mkdir -p "$root/sumo_nets/envelope/$1"
    cp "$tmp/$1/$1".{nod,edg,con,net}.xml "$tmp/$1/$1.sumocfg" "$root/sumo_nets/envelope/$1/"
}
make env1 1 right 200 3.7
make env2 2 left 100 3.2
make env3 3 right 300 3.5
make env4 4 right 180 3.3
echo "envelope-nets: wrote $root/sumo_nets/envelope/env1–4"
