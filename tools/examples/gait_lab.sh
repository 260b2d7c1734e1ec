#!/usr/bin/env bash
# The gait-lab worked example of docs/gait-lab.md, end to end with Sinew's own
# commands: OpenSim's generic gait2354 -> scaled to subject01 (sinew scale) ->
# inverse kinematics of the walk (sinew ik) -> hamstring and psoas lengths over
# the walk (sinew analyze) -> a simulated hamstring lengthening over the gait
# cycle (sinew surgery --motion). The figures of the page are copied into
# docs/gait-lab/.
#
#   tools/examples/gait_lab.sh [OUT]      (default out/gait-lab; build/bin/sinew, or $SINEW)
#
# Inputs: OpenSim's pipeline in ../shared/reference/opensim-pipelines/gait2354
# (or $SINEW_REFERENCE_DIR/opensim-pipelines/gait2354). Where this build has no
# `sinew scale` or `sinew ik`, the later steps use OpenSim's own scaled model
# and IK motion from that folder, and say so.
set -euo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
cd "$here"
SINEW=${SINEW:-build/bin/sinew}
REF=${SINEW_REFERENCE_DIR:-$here/../shared/reference}
G=$REF/opensim-pipelines/gait2354
OUT=${1:-out/gait-lab}
FIG=docs/gait-lab
[ -x "$SINEW" ] || { echo "no $SINEW: build it first (cmake --build build --target sinew)" >&2; exit 1; }
[ -d "$G" ] || { echo "no OpenSim pipeline at $G" >&2; exit 1; }
mkdir -p "$OUT" "$FIG"
# A subcommand of this build: listed under "Subcommands:" in `sinew --help`.
has() { "$SINEW" --help | awk '/^Subcommands:/ { f = 1; next } f { print $1 }' | grep -qx "$1"; }
inputs=$OUT/inputs.txt
: >"$inputs"

echo "== 1. scale the generic gait2354 to subject01 (72.6 kg, static trial)"
if has scale; then
    "$SINEW" scale "$REF/osim-models/gait2354_simbody.osim" --setup "$G/subject01_Setup_Scale.xml" --out "$OUT/subject01"
    MODEL=$OUT/subject01/model.yaml
    echo "model: sinew scale of gait2354_simbody.osim ($MODEL)" >>"$inputs"
else
    MODEL=$G/subject01_simbody.osim
    echo "sinew scale is not in this build: using OpenSim's scaled subject01 ($MODEL)"
    echo "model: OpenSim's scaled subject01_simbody.osim (no sinew scale in this build)" >>"$inputs"
fi

echo "== 2. inverse kinematics of the walk"
if has ik; then
    "$SINEW" ik "$MODEL" --markers "$G/subject01_walk1.trc" --setup "$G/subject01_Setup_IK.xml" \
        --out "$OUT/subject01_walk1_ik.mot"
    MOTION=$OUT/subject01_walk1_ik.mot
    echo "motion: sinew ik of subject01_walk1.trc ($MOTION)" >>"$inputs"
else
    MOTION=$G/OutputReference/subject01_walk1_ik.mot
    echo "sinew ik is not in this build: using OpenSim's IK of the walk ($MOTION)"
    echo "motion: OpenSim's OutputReference/subject01_walk1_ik.mot (no sinew ik in this build)" >>"$inputs"
fi

echo "== 3. the right gait cycle from the force plates (vertical force crossing 20 N)"
# Columns of subject01_walk1_grf.mot: time, then the right foot's force (vx, vy,
# vz): ground_force_vy, the third column, is the right foot's vertical force
# (subject01_walk1_grf.xml: ExternalForce "right", force_identifier ground_force_v).
strikes=$(awk 'f { if (prev < 20 && $3 >= 20) print $1; prev = $3 } /^time/ { f = 1; prev = 1e9 }' \
    "$G/subject01_walk1_grf.mot")
off=$(awk 'f { if (prev >= 20 && $3 < 20 && $1 > t0) { print $1; exit } prev = $3 } /^time/ { f = 1; prev = 0 }' \
    t0="$(echo "$strikes" | head -1)" "$G/subject01_walk1_grf.mot")
T0=$(echo "$strikes" | sed -n 1p)
T1=$(echo "$strikes" | sed -n 2p)
echo "right heel strikes at $T0 s and $T1 s, right toe off at $off s"
echo "gait cycle: right heel strike $T0 s to $T1 s, toe off $off s" >>"$inputs"

echo "== 4. muscle lengths and moment arms over the walk"
mkdir -p "$OUT/analyze"
"$SINEW" analyze "$MODEL" --motion "$MOTION" --muscles bifemlh_r,grac_r,psoas_r,iliacus_r --out "$OUT/analyze"

echo "== 5. the hamstring lengthening over the gait cycle"
"$SINEW" surgery "$MODEL" docs/examples/gait-lab/hamstring-lengthening-gait2354.yaml --motion "$MOTION" \
    --cycle "$T0:$T1" --muscles bifemlh_r,psoas_r \
    --y mt_length,normalized_fiber_length,tendon_force,moment:knee_angle_r --out "$OUT/surgery-subject01" |
    tee "$OUT/surgery-subject01.txt"
cp "$OUT/surgery-subject01/motion_mt_length.png" "$FIG/subject01_mt_length.png"
cp "$OUT/surgery-subject01/motion_normalized_fiber_length.png" "$FIG/subject01_normalized_fiber_length.png"
cp "$OUT/surgery-subject01/motion_tendon_force.png" "$FIG/subject01_tendon_force.png"
cp "$OUT/surgery-subject01/motion_moment_knee_angle_r.png" "$FIG/subject01_knee_moment.png"

echo "== 6. the medial hamstrings (semimem_r, semiten_r), which gait2354 lacks: gait2392 on the same walk"
G2392=$REF/osim-models/gait2392_thelen2003muscle.osim
M2392=$G2392
if has scale && "$SINEW" scale "$G2392" --setup "$G/subject01_Setup_Scale.xml" --out "$OUT/subject01-gait2392"; then
    M2392=$OUT/subject01-gait2392/model.yaml
    echo "gait2392: scaled to subject01 by sinew scale ($M2392)" >>"$inputs"
else
    echo "gait2392 is not scaled to subject01 (no sinew scale, or it failed): the generic adult gait2392"
    echo "gait2392: the generic, unscaled gait2392_thelen2003muscle.osim" >>"$inputs"
fi
"$SINEW" surgery "$M2392" models/delp1990/surgeries/hamstring-lengthening.yaml --motion "$MOTION" \
    --cycle "$T0:$T1" --muscles semimem_r,semiten_r,bifemlh_r \
    --y mt_length,normalized_fiber_length,tendon_force --out "$OUT/surgery-gait2392" | tee "$OUT/surgery-gait2392.txt"
cp "$OUT/surgery-gait2392/motion_mt_length.png" "$FIG/gait2392_mt_length.png"
cp "$OUT/surgery-gait2392/motion_normalized_fiber_length.png" "$FIG/gait2392_normalized_fiber_length.png"
cp "$OUT/surgery-gait2392/motion_tendon_force.png" "$FIG/gait2392_tendon_force.png"

echo "== inputs used"
cat "$inputs"
echo "figures in $FIG/, tables in $OUT/"
