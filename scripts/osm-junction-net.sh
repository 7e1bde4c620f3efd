#!/usr/bin/env bash
# Regenerates the bundled OSM-format junction (sumo_nets/osm-junction): the
# OSM file from scripts/osm-junction.py, imported by the pinned netconvert as a
# user would import an OpenStreetMap extract (docs/networks.md):
#   --ramps.guess --ramps.ramp-length 250   acceleration lanes where ramps join
#   --geometry.remove --junctions.join      the usual clean-up of an import
# Footways, cycleways, sidewalks (--osm.sidewalks) and bike lanes
# (--osm.bike-access) stay in, as in any uncut import.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/ensure-sumo.sh" >/dev/null
dir="$root/sumo_nets/osm-junction"
python3 "$root/scripts/osm-junction.py" "$dir/junction.osm.xml"
"$root/.venv/bin/netconvert" --osm-files "$dir/junction.osm.xml" \
    --ramps.guess --ramps.ramp-length 250 --geometry.remove --junctions.join \
    --osm.sidewalks --osm.bike-access --no-turnarounds --output.street-names \
    -o "$dir/junction.net.xml"
echo "osm-junction-net.sh: wrote $dir/junction.net.xml"
