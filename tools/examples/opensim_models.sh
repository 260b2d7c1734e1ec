#!/usr/bin/env bash
# Every .osim model of a folder (OpenSim's public collection, opensim-org/opensim-models
# Models/, copied flat), tried as a user would: `sinew info` (does it import, how many
# warnings, muscles) and `sinew simulate --duration 0.1 --excite all=0.3` for the models
# with muscles or actuators. Prints one table row per model:
#
#   tools/examples/opensim_models.sh DIR [OUT]   (build/bin/sinew, or $SINEW; OUT default: a temporary folder)
#
# Columns: model, imports? (yes / no), warnings (import warnings), muscles, actuators
# (*Actuator elements in the file), simulates? (yes / no / "-" with nothing to excite),
# real-time factor (simulated time / wall time of the 0.1 s run). A model that fails
# has its error in OUT/NAME.info.txt or OUT/NAME.simulate.txt.
set -uo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
SINEW=${SINEW:-$here/build/bin/sinew}
DIR=${1:?usage: opensim_models.sh DIR [OUT]}
OUT=${2:-$(mktemp -d /tmp/sinew-opensim-models-XXXXXX)}
[ -x "$SINEW" ] || { echo "no $SINEW: build it first (cmake --build build --target sinew)" >&2; exit 1; }
[ -d "$DIR" ] || { echo "no folder $DIR" >&2; exit 1; }
mkdir -p "$OUT"
shopt -s nullglob
files=("$DIR"/*.osim)
[ ${#files[@]} -gt 0 ] || { echo "no .osim file in $DIR" >&2; exit 1; }

printf '%-56s %-8s %8s %8s %9s %-10s %s\n' model 'imports?' warnings muscles actuators 'simulates?' real-time
imported=0 simulated=0 tried=0
reasons=()
# The first line of a log that says what went wrong.
why() { grep -m1 -E '^(error: |/)' "$1" | cut -c1-220; }
for f in "${files[@]}"; do
    name=$(basename "$f" .osim)
    info=$OUT/$name.info.txt
    sim=$OUT/$name.simulate.txt
    actuators=$(grep -Eo '<[A-Za-z0-9_]*Actuator[[:space:]>]' "$f" | wc -l)
    if "$SINEW" info "$f" >"$info" 2>&1; then
        imports=yes; imported=$((imported + 1))
        # The import's warnings (not the mesh files this checkout lacks).
        warnings=$(grep '^warning:' "$info" | grep -vc 'mesh file(s) not found')
        muscles=$(sed -n 's/^muscles (\([0-9]*\)).*/\1/p' "$info" | head -1)
        muscles=${muscles:-0}
    else
        imports=no; warnings=-; muscles=-
        reasons+=("$name: does not import: $(why "$info")")
    fi
    simulates=- rtf=-
    if [ "$imports" = yes ] && { [ "$muscles" != 0 ] || [ "$actuators" != 0 ]; }; then
        tried=$((tried + 1))
        if "$SINEW" simulate "$f" --duration 0.1 --excite all=0.3 --out "$OUT/$name" >"$sim" 2>&1; then
            simulates=yes; simulated=$((simulated + 1))
            rtf=$(sed -n 's/.*(\([0-9.eE+-]*\) x real time.*/\1/p' "$sim" | head -1)
        else
            simulates=no
            reasons+=("$name: does not simulate: $(why "$sim")")
        fi
    fi
    printf '%-56s %-8s %8s %8s %9s %-10s %s\n' "$name" "$imports" "$warnings" "$muscles" "$actuators" "$simulates" "$rtf"
done
if [ ${#reasons[@]} -gt 0 ]; then
    echo
    printf '%s\n' "${reasons[@]}"
fi
echo
echo "$imported of ${#files[@]} import; $simulated of $tried with muscles or actuators simulate (logs in $OUT)"
