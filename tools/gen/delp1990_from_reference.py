#!/usr/bin/env python3
"""Generate Sinew's shipped Delp 1990 right-leg model from the reference JSON.

    python3 tools/gen/delp1990_from_reference.py [--reference DIR] [--geometry DIR] [--output FILE]

Inputs (defaults relative to the repository root, i.e. two levels above this file):
  --reference  the folder extracted from the two OpenSim models (default
               ../shared/reference/delp1990 next to the repository). It is read as
               DIR/bothlegs/{bodies,joints,muscles,wrap_objects}.json  (BothLegs.osim:
               geometry, joints, patella couplers, paths, muscle parameters, curves)
               DIR/bodies.json                                          (gait2392: masses)
  --geometry   the bone meshes (default ../shared/reference/geometry), used only to
               check the landmarks read off them (MESH_LANDMARKS); skipped if absent
  --markers    OpenSim's gait2354 marker set (default ../shared/reference/opensim-pipelines/
               gait2354/gait2354_Scale_MarkerSet.xml): the pelvis and right-leg markers
               (MARKERS) are copied from it
  --frames-model  gait2354_simbody.osim (default ../shared/reference/osim-models/), whose
               body frames the marker set is given in; checked to be Delp 1990's (same joint
               frames, knee functions and bone meshes), so the markers need no transform
Output:
  --output     models/delp1990/model.yaml (Sinew model format, docs/model-format.md)

The script only renames and converts units: every number is copied from the
reference files (the markers from the gait2354 marker set), except two landmarks read off the reference bone meshes
(MESH_LANDMARKS, checked against the meshes when they are present). Angles (radians there) become degrees with deg = rad*180/pi and
are written with Python's repr (shortest round-trip form); nothing is rounded.
Lengths, masses and forces are unchanged. Before writing, the generated model is
checked (counts, names, references) and every muscle group is checked against
the sign of its members' moment arms, computed here from the generated model
itself. Any inconsistency stops the script with a message; nothing is written.

Standard library only. If PyYAML happens to be installed, the written file is
also re-read with it and compared with the data it was generated from.
"""

import argparse
import json
import math
import os
import re
import sys
import textwrap
import xml.etree.ElementTree as ET

REPO_ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DEFAULT_REFERENCE = os.path.join(os.path.dirname(REPO_ROOT), "shared", "reference", "delp1990")
DEFAULT_OUTPUT = os.path.join(REPO_ROOT, "models", "delp1990", "model.yaml")
DEFAULT_GEOMETRY = os.path.join(os.path.dirname(REPO_ROOT), "shared", "reference", "geometry")
DEFAULT_MARKERS = os.path.join(os.path.dirname(REPO_ROOT), "shared", "reference", "opensim-pipelines",
                               "gait2354", "gait2354_Scale_MarkerSet.xml")
DEFAULT_FRAMES_MODEL = os.path.join(os.path.dirname(REPO_ROOT), "shared", "reference", "osim-models",
                                    "gait2354_simbody.osim")

# Provenance, copied from the reference README ("Where the numbers come from").
SOURCES = {
    "bothlegs": ("opensim-org/opensim-core",
                 "Applications/Analyze/tests/resources/BothLegs.osim",
                 "0435b081dc383498e217f92ca63bb97616145c14"),
    "gait2392": ("opensim-org/opensim-models",
                 "Models/Gait2392_Simbody/gait2392_thelen2003muscle.osim",
                 "20a888b9655e73fb84963d6e03eee3752cf6074b"),
    "gait2354_markers": ("opensim-org/opensim-models",
                         "Pipelines/Gait2354_Simbody/gait2354_Scale_MarkerSet.xml",
                         "20a888b9655e73fb84963d6e03eee3752cf6074b"),
}

# ---------------------------------------------------------------------------
# Renaming tables: BothLegs name -> Sinew (gait2392-style) name.
# ---------------------------------------------------------------------------

SEGMENTS = {            # in BothLegs body order
    "pelvis": "pelvis",
    "femur": "femur_r",
    "tibia": "tibia_r",
    "patella": "patella_r",
    "talus": "talus_r",
    "calcn": "calcn_r",
    "toes": "toes_r",
}

JOINTS = {              # in BothLegs joint order
    "pelvis": "ground_pelvis",
    "hip": "hip_r",
    "femoral-tibial": "knee_r",
    "tp": "tibiopatellar_r",
    "ankle": "ankle_r",
    "subtalar": "subtalar_r",
    "toe": "mtp_r",
}

COORDINATES = {
    "r_hip_flexion": "hip_flexion_r",
    "r_hip_adduction": "hip_adduction_r",
    "r_hip_rotation": "hip_rotation_r",
    "r_knee_angle": "knee_angle_r",
    "r_ankle_angle": "ankle_angle_r",
    "r_subt_angle": "subtalar_angle_r",
    "r_mtp_angle": "mtp_angle_r",
    "tp_r3": "patella_angle_r",
    "tp_tx": "patella_tx_r",
    "tp_ty": "patella_ty_r",
    "tp_tz": "patella_tz_r",
}

# The BothLegs pelvis joint has three rotations about ground. Sinew's default
# model fixes the pelvis to ground, so these are dropped and ground_pelvis is a
# weld; its six transform entries are kept with their axes, as constants 0.
DROPPED_COORDINATES = {"rZ", "rX", "rY"}

COUPLINGS = {
    "tp_r3_con": "patella_angle_r_coupling",
    "tp_tx_con": "patella_tx_r_coupling",
    "tp_ty_con": "patella_ty_r_coupling",
    "tp_tz_con": "patella_tz_r_coupling",
}

# The 43 muscles of Delp 1990, in gait2392 file order.
MUSCLES = [
    ("GMED1", "glut_med1_r"), ("GMED2", "glut_med2_r"), ("GMED3", "glut_med3_r"),
    ("GMIN1", "glut_min1_r"), ("GMIN2", "glut_min2_r"), ("GMIN3", "glut_min3_r"),
    ("SEMIMEM", "semimem_r"), ("SEMITEN", "semiten_r"), ("BIFEMLH", "bifemlh_r"),
    ("BIFEMSH", "bifemsh_r"), ("SAR", "sar_r"), ("ADDLONG", "add_long_r"),
    ("ADDBREV", "add_brev_r"), ("AMAG1", "add_mag1_r"), ("AMAG2", "add_mag2_r"),
    ("AMAG3", "add_mag3_r"), ("TFL", "tfl_r"), ("PECT", "pect_r"), ("GRA", "grac_r"),
    ("GMAX1", "glut_max1_r"), ("GMAX2", "glut_max2_r"), ("GMAX3", "glut_max3_r"),
    ("ILIACUS", "iliacus_r"), ("PSOAS", "psoas_r"), ("QUADFEM", "quad_fem_r"),
    ("GLEM", "gem_r"), ("PERI", "peri_r"), ("RF", "rect_fem_r"),
    ("VASMED", "vas_med_r"), ("VASINT", "vas_int_r"), ("VASLAT", "vas_lat_r"),
    ("MEDGAS", "med_gas_r"), ("LATGAS", "lat_gas_r"), ("SOL", "soleus_r"),
    ("TIBPOST", "tib_post_r"), ("FLEXDIG", "flex_dig_r"), ("FLEXHAL", "flex_hal_r"),
    ("TIBANT", "tib_ant_r"), ("PERBREV", "per_brev_r"), ("PERLONG", "per_long_r"),
    ("PERTERT", "per_tert_r"), ("EXTDIG", "ext_dig_r"), ("EXTHAL", "ext_hal_r"),
]

# Right-leg BothLegs actuators that are not among Delp 1990's 43 muscles.
LEFT_OUT_MUSCLES = {
    "HAMSTRINGS": "2-point lumped hamstring, duplicates BIFEMLH",
    "SOLSTIF": "stiff-tendon duplicate of SOL (tendon curve x100)",
    "LIGPAT": "patellar ligament (tibia to patella), not a muscle",
    "TPOST2": "alternative tibialis posterior path",
}

# Muscle parameters written to the file: Sinew name -> (BothLegs property, is angle).
# The Schutte 1993 activation/damping properties (time_scale, activation1,
# activation2, damping) have no Sinew equivalent and are not written.
PARAMETERS = [
    ("max_isometric_force", "max_isometric_force", False),
    ("optimal_fiber_length", "optimal_fiber_length", False),
    ("tendon_slack_length", "tendon_slack_length", False),
    ("pennation_angle", "pennation_angle_at_optimal", True),
    ("max_contraction_velocity", "max_contraction_velocity", False),
]

# The curve set shared by all 43 muscles: BothLegs curve -> (muscle curve key, model curve name).
CURVES = [
    ("active_force_length_curve", "active_force_length", "delp1990_active_force_length"),
    ("passive_force_length_curve", "passive_force_length", "delp1990_passive_force_length"),
    ("tendon_force_length_curve", "tendon_force_length", "delp1990_tendon_force_length"),
]

# Muscle groups by primary function (rationale in models/delp1990/README.md).
# Each group names the coordinate whose moment arm defines it and the expected
# sign of the moment arm r = -dL/dq: hip flexion, hip adduction, hip internal
# rotation, knee extension (flexion is negative), ankle dorsiflexion and
# subtalar inversion are positive.
GROUPS = [
    ("hip_flexors", "hip_flexion_r", +1,
     ["iliacus_r", "psoas_r", "rect_fem_r", "sar_r", "tfl_r", "pect_r"]),
    ("hip_extensors", "hip_flexion_r", -1,
     ["glut_max1_r", "glut_max2_r", "glut_max3_r", "semimem_r", "semiten_r", "bifemlh_r",
      "add_mag3_r"]),
    ("hip_abductors", "hip_adduction_r", -1,
     ["glut_med1_r", "glut_med2_r", "glut_med3_r", "glut_min1_r", "glut_min2_r", "glut_min3_r",
      "tfl_r"]),
    ("hip_adductors", "hip_adduction_r", +1,
     ["add_long_r", "add_brev_r", "add_mag1_r", "add_mag2_r", "add_mag3_r", "pect_r", "grac_r"]),
    ("hip_internal_rotators", "hip_rotation_r", +1,
     ["glut_med1_r", "glut_min1_r", "tfl_r"]),
    ("hip_external_rotators", "hip_rotation_r", -1,
     ["quad_fem_r", "gem_r", "peri_r", "glut_max1_r", "glut_max2_r", "glut_max3_r"]),
    ("knee_flexors", "knee_angle_r", -1,
     ["semimem_r", "semiten_r", "bifemlh_r", "bifemsh_r", "grac_r", "med_gas_r", "lat_gas_r"]),
    ("knee_extensors", "knee_angle_r", +1,
     ["rect_fem_r", "vas_med_r", "vas_int_r", "vas_lat_r"]),
    ("plantarflexors", "ankle_angle_r", -1,
     ["soleus_r", "med_gas_r", "lat_gas_r"]),
    ("dorsiflexors", "ankle_angle_r", +1,
     ["tib_ant_r", "ext_dig_r", "ext_hal_r", "per_tert_r"]),
    ("invertors", "subtalar_angle_r", +1,
     ["tib_post_r", "tib_ant_r"]),
    ("evertors", "subtalar_angle_r", -1,
     ["per_brev_r", "per_long_r", "per_tert_r"]),
]

# Poses (file units, degrees) at which each group's moment-arm sign is required.
# Neutral standing plus a mid-range pose; the coordinates not named are 0.
CHECK_POSES = [
    {},
    {"hip_flexion_r": 30.0, "knee_angle_r": -30.0, "ankle_angle_r": -10.0},
]

# Landmarks for surgery plans (models/delp1990/surgeries/). Most are at the
# location of an existing BothLegs path point: (landmark, segment, BothLegs
# muscle, path point).
LANDMARKS = [
    ("calcaneal_tuberosity_r", "calcn_r", "SOL", "SOL-P2"),      # Achilles insertion (= MEDGAS-P4, LATGAS-P4)
    ("navicular_tuberosity_r", "calcn_r", "TIBPOST", "TIBPOST-P4"),  # tibialis posterior insertion
    ("medial_cuneiform_r", "calcn_r", "TIBANT", "TIBANT-P3"),    # tibialis anterior insertion
    ("dorsum_midfoot_r", "calcn_r", "EXTDIG", "EXTDIG-P3"),      # dorsum over the middle/lateral cuneiforms
    ("tibial_tuberosity_r", "tibia_r", "LIGPAT", "LIGPAT-P1"),   # patellar ligament insertion
    ("ischial_tuberosity_r", "pelvis", "BIFEMLH", "BIFEMLH-P1"), # hamstring origin
    # Sartorius insertion on the anteromedial tibia (pes anserinus), the target of a
    # distal rectus femoris transfer.
    ("sartorius_insertion_r", "tibia_r", "SAR", "SAR-P5"),
    # Where the anterior-compartment tendons cross the front of the ankle under the
    # superior extensor retinaculum, just lateral of the tibialis anterior (EXTDIG-P2;
    # EXTHAL-P2, PERTERT-P2 and TIBANT-P2 are within 2.5 cm): the anterior route of a
    # tibialis posterior transfer.
    ("extensor_retinaculum_r", "tibia_r", "EXTDIG", "EXTDIG-P2"),
]

# Landmarks that no BothLegs path point marks, read off the bone meshes
# (shared/reference/geometry, the BothLegs meshes in segment frames):
# (landmark, segment, location in m rounded to 0.1 mm like the BothLegs points,
# how it was found). check_mesh_landmarks() repeats each construction when the
# meshes are present and fails if it no longer gives the stated location.
MESH_LANDMARKS = [
    # The window in the interosseous membrane through which a tibialis posterior
    # transfer is passed to the front of the leg, about 5 cm above the ankle:
    # the section y = -0.36 of tibia_r.vtp and fibula_r.vtp (5.5 cm above the
    # distal end of the tibia mesh, y = -0.4153), halfway between the closest
    # points of the tibia's lateral (interosseous) border and the fibula's medial
    # border, which the membrane joins.
    ("interosseous_window_r", "tibia_r", [-0.004, -0.36, 0.0212], "interosseous_window"),
    # Dorsum of the base of the third metatarsal, the usual target of an anterior
    # tibialis posterior transfer: in foot.vtp each of the 11 foot bones is a
    # separate connected piece; the five metatarsals are the five that reach
    # furthest forward; the third is the middle one from medial to lateral (by mean
    # z). The landmark is its most dorsal vertex (largest y) within 6 mm of its
    # proximal end (the base): (0.103282, 0.032093, 0.007235) in the mesh.
    ("third_metatarsal_base_dorsum_r", "calcn_r", [0.1033, 0.0321, 0.0072], "third_metatarsal_base"),
]

# Motion-capture markers for scaling and inverse kinematics: the pelvis and
# right-leg markers of OpenSim's gait2354 marker set (the set its Scale and IK
# setups use), in its order. gait2354's bodies are Delp 1990's SIMM bones with
# the same names and frames (check_marker_frames), so each marker keeps its
# body and location. The left-leg and torso markers have no segment here.
MARKERS = [
    "R.ASIS", "L.ASIS", "V.Sacral",                             # pelvis
    "R.Thigh.Upper", "R.Thigh.Front", "R.Thigh.Rear",           # femur_r
    "R.Knee.Lat", "R.Knee.Med",                                 # femur_r, epicondyles
    "R.Shank.Upper", "R.Shank.Front", "R.Shank.Rear",           # tibia_r
    "R.Ankle.Lat", "R.Ankle.Med",                               # tibia_r, malleoli
    "R.Heel", "R.Midfoot.Sup", "R.Midfoot.Lat",                 # calcn_r
    "R.Toe.Lat", "R.Toe.Med", "R.Toe.Tip",                      # calcn_r (gait2354 puts them there)
]

# The joints whose frames place the marker bodies, by their (shared) names.
MARKER_FRAME_JOINTS = ["hip_r", "knee_r", "ankle_r", "subtalar_r", "mtp_r"]

# ---------------------------------------------------------------------------
# Small helpers
# ---------------------------------------------------------------------------


class GenerationError(Exception):
    pass


def fail(message):
    raise GenerationError(message)


def rad2deg(value):
    """The one angle conversion used everywhere."""
    return value * 180 / math.pi


def load_json(path):
    with open(path, encoding="utf-8") as f:
        return json.load(f)


def by_name(items, what):
    table = {}
    for item in items:
        if item["name"] in table:
            fail(f"duplicate {what} {item['name']!r} in the reference")
        table[item["name"]] = item
    return table


# ---------------------------------------------------------------------------
# Conversion of the reference data into the model's data (file units)
# ---------------------------------------------------------------------------


def convert_function(fn, x_is_angle, y_is_angle, where):
    """An OpenSim function as a Sinew function dict; None for the identity.

    x_is_angle: the argument is a rotational coordinate (x knots in degrees).
    y_is_angle: the value is an angle (y in degrees).
    """
    kind = fn["type"]
    fx = rad2deg if x_is_angle else (lambda v: v)
    fy = rad2deg if y_is_angle else (lambda v: v)
    if kind == "Constant":
        return {"type": "constant", "value": fy(fn["value"])}
    if kind == "LinearFunction":
        slope, intercept = fn["coefficients"]
        if slope == 1.0 and intercept == 0.0 and x_is_angle == y_is_angle:
            return None  # identity, implied by `coordinate:` alone
        # slope: value unit per argument unit
        slope = slope * (180 / math.pi if y_is_angle else 1) / (180 / math.pi if x_is_angle else 1)
        return {"type": "linear", "slope": slope, "intercept": fy(intercept)}
    if kind in ("NaturalCubicSpline", "SimmSpline"):
        # NaturalCubicSpline is loaded by OpenSim 4 as SimmSpline.
        if fn.get("evaluated_as", "SimmSpline") != "SimmSpline":
            fail(f"{where}: unexpected spline evaluation {fn.get('evaluated_as')!r}")
        return {"type": "spline", "x": [fx(v) for v in fn["x"]], "y": [fy(v) for v in fn["y"]]}
    fail(f"{where}: unsupported function type {kind!r}")


def convert_frame(frame):
    return {"translation": list(frame["translation"]),
            "orientation": [rad2deg(v) for v in frame["orientation"]]}


def convert_segments(bl_bodies, g_bodies):
    segments = []
    for bl_name, name in SEGMENTS.items():
        body = bl_bodies.get(bl_name) or fail(f"BothLegs body {bl_name!r} missing")
        meshes = []
        for geom in body["geometry"]:
            # The format has no per-mesh transform or scale; make sure none is needed.
            if any(v != 0 for v in geom.get("transform", [0] * 6)) or \
                    any(v != 1 for v in geom.get("scale_factors", [1, 1, 1])):
                fail(f"body {bl_name!r}: mesh {geom['mesh_file']} has a transform or scale")
            meshes.append(geom["mesh_file"])
        seg = {"name": name}
        mass_body = g_bodies.get(name)
        if mass_body is not None:
            # gait2392 mass properties are in its own body frame; that frame must be
            # the BothLegs one (same joint location in the parent, zero child offset).
            for key in ("joint_frame_in_parent", "joint_frame_in_child"):
                if mass_body[key] != body[key]:
                    fail(f"body {name!r}: gait2392 {key} differs from BothLegs")
            i = mass_body["inertia"]
            seg["mass"] = mass_body["mass"]
            seg["mass_center"] = list(mass_body["mass_center"])
            seg["inertia"] = [i["xx"], i["yy"], i["zz"], i["xy"], i["xz"], i["yz"]]
        elif name == "patella_r":
            # No gait2392 patella: massless, moved kinematically by the knee couplers.
            seg["mass"] = 0.0
            seg["mass_center"] = [0.0, 0.0, 0.0]
            seg["inertia"] = [0.0] * 6
        else:
            fail(f"gait2392 body {name!r} missing from the top-level bodies.json")
        seg["meshes"] = meshes
        segments.append(seg)
    return segments


def convert_joints(bl_joints):
    """Joints, and a table coordinate name -> motion ('rotational'/'translational')."""
    joints, motion = [], {}
    for bl_name, name in JOINTS.items():
        jt = bl_joints.get(bl_name) or fail(f"BothLegs joint {bl_name!r} missing")
        if jt["type"] != "CustomJoint" or jt.get("reverse"):
            fail(f"joint {bl_name!r}: expected a forward CustomJoint")
        coords = []
        for c in jt["coordinates"]:
            if c["name"] in DROPPED_COORDINATES:
                continue
            cname = COORDINATES.get(c["name"]) or fail(f"no Sinew name for coordinate {c['name']!r}")
            rot = c["motion_type"] == "rotational"
            conv = rad2deg if rot else (lambda v: v)
            motion[cname] = c["motion_type"]
            coords.append({
                "name": cname,
                "motion": c["motion_type"],
                "default": conv(c["default_value"]),
                "range": [conv(c["range"][0]), conv(c["range"][1])],
                "clamped": bool(c["clamped"]),
                "locked": bool(c["locked"]),
            })
        transform = {}
        expected = ["rotation1", "rotation2", "rotation3", "translation1", "translation2", "translation3"]
        if [t["name"] for t in jt["spatial_transform"]] != expected:
            fail(f"joint {bl_name!r}: unexpected spatial_transform entries")
        for t in jt["spatial_transform"]:
            entry = {"axis": list(t["axis"])}
            y_is_angle = t["name"].startswith("rotation")
            kept = [c for c in t["coordinates"] if c not in DROPPED_COORDINATES]
            if len(t["coordinates"]) > 1:
                fail(f"joint {bl_name!r} {t['name']}: more than one coordinate")
            if kept:
                cname = COORDINATES[kept[0]]
                entry["coordinate"] = cname
                fn = convert_function(t["function"], motion[cname] == "rotational", y_is_angle,
                                      f"joint {bl_name} {t['name']}")
            elif t["coordinates"]:
                # A dropped pelvis coordinate: the entry becomes a constant 0 (weld).
                fn = None
            else:
                fn = convert_function(t["function"], False, y_is_angle, f"joint {bl_name} {t['name']}")
            # Constant 0 is the default for an entry without coordinate: leave it out.
            if fn is not None and not (fn["type"] == "constant" and fn["value"] == 0 and not kept):
                entry["function"] = fn
            transform[t["name"]] = entry
        joints.append({
            "name": name,
            "parent": SEGMENTS.get(jt["parent_body"], jt["parent_body"]),  # 'ground' stays
            "child": SEGMENTS[jt["child_body"]],
            "frame_in_parent": convert_frame(jt["parent_frame"]),
            "frame_in_child": convert_frame(jt["child_frame"]),
            "coordinates": coords,
            "spatial_transform": transform,
        })
    return joints, motion


def convert_couplings(bl_constraints, motion):
    couplings = []
    for bl_name, name in COUPLINGS.items():
        con = bl_constraints.get(bl_name) or fail(f"BothLegs constraint {bl_name!r} missing")
        if con["type"] != "CoordinateCouplerConstraint" or not con.get("enabled", True):
            fail(f"constraint {bl_name!r}: expected an enabled CoordinateCouplerConstraint")
        if len(con["independent_coordinate_names"]) != 1:
            fail(f"constraint {bl_name!r}: expected one independent coordinate")
        indep = COORDINATES[con["independent_coordinate_names"][0]]
        dep = COORDINATES[con["dependent_coordinate_name"]]
        fn = convert_function(con["function"], motion[indep] == "rotational",
                              motion[dep] == "rotational", f"constraint {bl_name}")
        if fn is None:
            fn = {"type": "linear", "slope": 1.0, "intercept": 0.0}
        if con["scale_factor"] != 1.0:
            # OpenSim: dependent = scale_factor * f(independent)
            fn = {"type": "multiplier", "scale": con["scale_factor"], "function": fn}
        couplings.append({"name": name, "dependent": dep, "independent": indep, "function": fn})
    return couplings


def convert_muscles(bl_muscles, motion):
    """The named curves and the 43 muscles."""
    shared = bl_muscles[MUSCLES[0][0]]["curves"]
    if sorted(shared) != sorted(c[0] for c in CURVES):
        fail(f"unexpected curve set {sorted(shared)}")
    curves = [{"name": model_name,
               "function": convert_function(shared[bl_key], False, False, f"curve {bl_key}")}
              for bl_key, _, model_name in CURVES]

    muscles = []
    for bl_name, name in MUSCLES:
        m = bl_muscles.get(bl_name) or fail(f"BothLegs muscle {bl_name!r} missing")
        if m["curves"] != shared:
            fail(f"muscle {bl_name!r} does not use the shared BothLegs curve set")
        if m["path_wraps"]:
            fail(f"muscle {bl_name!r} has path wraps, which are not converted")
        props = m["properties"]
        if props.get("isDisabled"):
            fail(f"muscle {bl_name!r} is disabled in BothLegs")
        muscle = {"name": name, "model": "zajac"}
        for key, bl_key, is_angle in PARAMETERS:
            muscle[key] = rad2deg(props[bl_key]) if is_angle else props[bl_key]
        muscle["curves"] = {key: model_name for _, key, model_name in CURVES}
        path = []
        for p in m["path_points"]:
            if not p["name"].startswith(bl_name + "-"):
                fail(f"path point {p['name']!r} does not start with {bl_name}-")
            point = {"name": name + p["name"][len(bl_name):],
                     "segment": SEGMENTS.get(p["body"]) or fail(f"unknown body {p['body']!r}"),
                     "location": list(p["location"])}
            if p["type"] == "ConditionalPathPoint":
                cname = COORDINATES[p["coordinate"]]
                conv = rad2deg if motion[cname] == "rotational" else (lambda v: v)
                point["active_when"] = {"coordinate": cname,
                                        "range": [conv(p["range"][0]), conv(p["range"][1])]}
            elif p["type"] != "PathPoint":
                fail(f"path point {p['name']!r}: unsupported type {p['type']!r}")
            path.append(point)
        muscle["path"] = path
        muscles.append(muscle)
    return curves, muscles


def convert_landmarks(bl_muscles):
    landmarks = []
    for name, segment, bl_muscle, point_name in LANDMARKS:
        points = {p["name"]: p for p in bl_muscles[bl_muscle]["path_points"]}
        p = points.get(point_name) or fail(f"landmark {name}: no path point {point_name}")
        if SEGMENTS[p["body"]] != segment:
            fail(f"landmark {name}: {point_name} is on {p['body']}, not {segment}")
        landmarks.append({"name": name, "segment": segment, "location": list(p["location"])})
    for name, segment, location, _ in MESH_LANDMARKS:
        landmarks.append({"name": name, "segment": segment, "location": list(location)})
    return landmarks


def xml_text(element, tag):
    child = element.find(tag)
    return child.text.strip() if child is not None and child.text else None


def xml_numbers(element, tag, where):
    text = xml_text(element, tag)
    if text is None:
        fail(f"{where}: no <{tag}>")
    return [float(v) for v in text.split()]


def convert_markers(marker_set_file):
    """MARKERS from an OpenSim MarkerSet file (2.x/3.x <body> or 4.x <socket_parent_frame>)."""
    found = {}
    for m in ET.parse(marker_set_file).getroot().iter("Marker"):
        name = m.get("name")
        body = xml_text(m, "body") or (xml_text(m, "socket_parent_frame") or "").rsplit("/", 1)[-1]
        location = xml_numbers(m, "location", f"marker {name}")
        if len(location) != 3:
            fail(f"marker {name}: location has {len(location)} numbers")
        found[name] = {"name": name, "segment": body, "location": location,
                       "fixed": (xml_text(m, "fixed") or "false").lower() == "true"}
    markers = []
    for name in MARKERS:
        marker = found.get(name) or fail(f"marker {name} is not in {marker_set_file}")
        if marker["segment"] not in SEGMENTS.values():
            fail(f"marker {name}: body {marker['segment']!r} is not a Delp 1990 segment")
        markers.append(marker)
    return markers


def osim_frames(osim_file):
    """gait2354 (4.x layout): per joint, (parent body, child body, parent offset, child offset), and
    per body its mesh files, and per joint its TransformAxis functions' knots."""
    root = ET.parse(osim_file).getroot()
    joints, meshes, functions = {}, {}, {}
    for body in root.iter("Body"):
        meshes[body.get("name")] = [g.text.strip() for g in body.iter("mesh_file")]
    for joint in root.iter("CustomJoint"):
        frames = {}
        for f in joint.iter("PhysicalOffsetFrame"):
            where = f"joint {joint.get('name')} frame {f.get('name')}"
            frames[f.get("name")] = (xml_text(f, "socket_parent").rsplit("/", 1)[-1],
                                     xml_numbers(f, "translation", where), xml_numbers(f, "orientation", where))
        parent, child = (frames[xml_text(joint, k)] for k in ("socket_parent_frame", "socket_child_frame"))
        joints[joint.get("name")] = (parent, child)
        for t in joint.iter("TransformAxis"):
            x, y = t.find(".//x"), t.find(".//y")
            if x is not None:
                functions[(joint.get("name"), t.get("name"))] = ([float(v) for v in x.text.split()],
                                                                 [float(v) for v in y.text.split()])
    return joints, meshes, functions


def check_marker_frames(model, osim_file):
    """The marker set is given in gait2354's body frames; they must be Delp 1990's for its
    locations to be copied unchanged: every joint placing a marker body has the same parent
    and child offsets (translation to 1e-12 m, orientation zero in both), the knee's translation
    functions are the same knots, and each body's bone is the same mesh."""
    joints, meshes, functions = osim_frames(osim_file)
    for name in MARKER_FRAME_JOINTS:
        j = next(j for j in model["joints"] if j["name"] == name)
        if name not in joints:
            fail(f"{osim_file}: no joint {name}")
        (pb, pt, po), (cb, ct, co) = joints[name]
        if (pb, cb) != (j["parent"], j["child"]):
            fail(f"joint {name}: gait2354 joins {pb} and {cb}, Delp 1990 {j['parent']} and {j['child']}")
        for what, mine, theirs in (("frame_in_parent", j["frame_in_parent"], (pt, po)),
                                   ("frame_in_child", j["frame_in_child"], (ct, co))):
            if any(abs(a - b) > 1e-12 for a, b in zip(mine["translation"], theirs[0])) \
                    or any(mine["orientation"]) or any(theirs[1]):
                fail(f"joint {name}: {what} differs from gait2354's; its markers would need a transform")
        # The knee's tibial translations place the tibia, not its frame on the bone, so
        # they need not agree for the markers; gait2354's splines have extra knots in
        # hyperextension and differ near full extension. Say by how much; a different
        # knee (over 2 mm) stops the script.
        for axis, t in j["spatial_transform"].items():
            theirs = functions.get((name, axis))
            if "function" not in t or t["function"]["type"] != "spline":
                continue
            if theirs is None:
                fail(f"joint {name} {axis}: gait2354 has no spline here")
            ours = simm_spline([math.radians(v) for v in t["function"]["x"]], t["function"]["y"])
            gait = simm_spline(*theirs)
            lo, hi = (math.radians(v) for v in j["coordinates"][0]["range"])
            worst = max((abs(ours(q) - gait(q)), q) for q in (lo + (hi - lo) * i / 240 for i in range(241)))
            if worst[0] > 0.002:
                fail(f"joint {name} {axis}: differs from gait2354's by {worst[0] * 1000:.2f} mm")
            print(f"note: {name} {axis} differs from gait2354's by at most {worst[0] * 1000:.2f} mm "
                  f"(at {math.degrees(worst[1]):.0f} degrees)")
    for seg in model["segments"]:
        if seg["name"] in meshes and seg["meshes"][:1] != [m for m in meshes[seg["name"]]
                                                           if m == seg["meshes"][0]][:1]:
            fail(f"segment {seg['name']}: bone mesh {seg['meshes'][0]} is not among gait2354's {meshes[seg['name']]}")


# ---------------------------------------------------------------------------
# Landmarks from the bone meshes (MESH_LANDMARKS): the constructions, repeated
# ---------------------------------------------------------------------------


def read_vtp(path):
    """Points (m, segment frame) and polygons of an ASCII VTK PolyData file."""
    with open(path, encoding="utf-8") as f:
        text = f.read()
    arrays = re.findall(r"<DataArray([^>]*)>(.*?)</DataArray>", text, re.S)
    points = connectivity = offsets = None
    for attributes, body in arrays:
        if 'NumberOfComponents="3"' in attributes and points is None:
            v = [float(x) for x in body.split()]
            points = [v[i:i + 3] for i in range(0, len(v), 3)]
        elif 'Name="connectivity"' in attributes:
            connectivity = [int(x) for x in body.split()]
        elif 'Name="offsets"' in attributes:
            offsets = [int(x) for x in body.split()]
    if points is None or connectivity is None or offsets is None:
        fail(f"{path}: expected ASCII points, connectivity and offsets")
    polys, start = [], 0
    for end in offsets:
        polys.append(connectivity[start:end])
        start = end
    return points, polys


def mesh_pieces(points, polys):
    """The connected pieces of a mesh, as lists of point indices."""
    parent = list(range(len(points)))

    def root(a):
        while parent[a] != a:
            parent[a] = parent[parent[a]]
            a = parent[a]
        return a
    for poly in polys:
        for b in poly[1:]:
            parent[root(b)] = root(poly[0])
    pieces = {}
    for i in range(len(points)):
        pieces.setdefault(root(i), []).append(i)
    return list(pieces.values())


def mesh_section(points, polys, y):
    """(x, z) where the mesh's edges cross the plane at height y."""
    crossings, seen = [], set()
    for poly in polys:
        for a, b in zip(poly, poly[1:] + poly[:1]):
            edge = (min(a, b), max(a, b))
            if edge in seen:
                continue
            seen.add(edge)
            pa, pb = points[a], points[b]
            if (pa[1] - y) * (pb[1] - y) < 0:
                t = (y - pa[1]) / (pb[1] - pa[1])
                crossings.append((pa[0] + t * (pb[0] - pa[0]), pa[2] + t * (pb[2] - pa[2])))
    return crossings


def interosseous_window(geometry):
    y = -0.36
    tibia = mesh_section(*read_vtp(os.path.join(geometry, "tibia_r.vtp")), y)
    fibula = mesh_section(*read_vtp(os.path.join(geometry, "fibula_r.vtp")), y)
    _, t, f = min((math.dist(a, b), a, b) for a in tibia for b in fibula)
    return [(t[0] + f[0]) / 2, y, (t[1] + f[1]) / 2]


def third_metatarsal_base(geometry):
    points, polys = read_vtp(os.path.join(geometry, "foot.vtp"))
    # The metatarsals are the five pieces that reach furthest forward (largest x).
    pieces = sorted(mesh_pieces(points, polys), key=lambda piece: max(points[i][0] for i in piece),
                    reverse=True)
    if len(pieces) != 11:
        fail(f"foot.vtp: expected 11 bones (calcaneus, cuboid, navicular, 3 cuneiforms, "
             f"5 metatarsals), found {len(pieces)} pieces")
    metatarsals = pieces[:5]
    metatarsals.sort(key=lambda piece: sum(points[i][2] for i in piece) / len(piece))  # medial (-z) first
    third = [points[i] for i in metatarsals[2]]
    proximal = min(p[0] for p in third)
    return max((p for p in third if p[0] < proximal + 0.006), key=lambda p: p[1])


def check_mesh_landmarks(geometry):
    """Each MESH_LANDMARKS location must be what its construction gives, to the 0.1 mm rounding."""
    if not os.path.isdir(geometry):
        print(f"note: no bone meshes at {geometry}; skipped the mesh landmark check")
        return
    constructions = {"interosseous_window": interosseous_window,
                     "third_metatarsal_base": third_metatarsal_base}
    for name, _, location, construction in MESH_LANDMARKS:
        found = constructions[construction](geometry)
        if any(abs(a - b) > 0.5e-4 + 1e-12 for a, b in zip(found, location)):
            fail(f"landmark {name}: the meshes give {found}, the table says {location}")


def build_model(reference, marker_set_file):
    bl = os.path.join(reference, "bothlegs")
    bl_bodies = by_name(load_json(os.path.join(bl, "bodies.json"))["bodies"], "body")
    bl_joints_file = load_json(os.path.join(bl, "joints.json"))
    bl_joints = by_name(bl_joints_file["joints"], "joint")
    bl_constraints = by_name(bl_joints_file["constraints"], "constraint")
    bl_muscles = by_name(load_json(os.path.join(bl, "muscles.json"))["muscles"], "muscle")
    g_bodies = by_name(load_json(os.path.join(reference, "bodies.json"))["bodies"], "body")
    if load_json(os.path.join(bl, "wrap_objects.json"))["wrap_objects"]:
        fail("BothLegs has wrap objects; this script does not convert them")

    # Every right-leg BothLegs muscle is either converted or knowingly left out.
    known = {b for b, _ in MUSCLES} | set(LEFT_OUT_MUSCLES)
    if set(bl_muscles) != known:
        fail(f"BothLegs muscles not accounted for: {sorted(set(bl_muscles) ^ known)}")

    segments = convert_segments(bl_bodies, g_bodies)
    joints, motion = convert_joints(bl_joints)
    couplings = convert_couplings(bl_constraints, motion)
    curves, muscles = convert_muscles(bl_muscles, motion)
    model = {
        "sinew_model": 1,
        "name": "delp1990_right_leg",
        "credits": ("Delp, S.L., Loan, J.P., Hoy, M.G., Zajac, F.E., Topp, E.L., Rosen, J.M.: "
                    "An interactive graphics-based model of the lower extremity to study "
                    "orthopaedic surgical procedures. IEEE Trans. Biomed. Eng. 37:757-767, 1990. "
                    "Geometry, paths and muscle parameters from OpenSim BothLegs.osim; masses "
                    "and inertias from OpenSim gait2392 (Anderson and Pandy 1999)."),
        "units": {"angle": "degrees", "length": "meters", "mass": "kilograms",
                  "force": "newtons", "time": "seconds"},
        "gravity": [0.0, -9.80665, 0.0],
        # Passive joint structures for forward dynamics (docs/model-format.md):
        # exponential limit springs K (N m), transition (degrees), damping (N m s/degree).
        "dynamics": {"joint_limit_stiffness": 1.0, "joint_limit_transition": 5.0, "joint_damping": 0.0},
        "segments": segments,
        "joints": joints,
        "couplings": couplings,
        "curves": curves,
        "muscles": muscles,
        "landmarks": convert_landmarks(bl_muscles),
        "groups": [{"name": g, "muscles": list(members)} for g, _, _, members in GROUPS],
        # Last, so that the file up to its groups reads as before the markers came.
        "markers": convert_markers(marker_set_file),
    }
    # Point counts per muscle must be BothLegs' own.
    for bl_name, name in MUSCLES:
        got = len(next(m for m in muscles if m["name"] == name)["path"])
        if got != len(bl_muscles[bl_name]["path_points"]):
            fail(f"muscle {name}: {got} path points, BothLegs has "
                 f"{len(bl_muscles[bl_name]['path_points'])}")
    return model


# ---------------------------------------------------------------------------
# Structural checks on the generated model
# ---------------------------------------------------------------------------


def check_structure(model):
    def unique(names, what):
        if len(set(names)) != len(names) or not all(names):
            fail(f"{what} names are not unique and non-empty: {names}")

    segs = [s["name"] for s in model["segments"]]
    unique(segs, "segment")
    if segs != list(SEGMENTS.values()):
        fail(f"segments {segs}")
    if len(model["joints"]) != 7 or len(model["couplings"]) != 4 or len(model["muscles"]) != 43:
        fail("expected 7 joints, 4 couplings and 43 muscles")
    if [m["name"] for m in model["muscles"]] != [n for _, n in MUSCLES]:
        fail("muscle names or order differ from the gait2392 list")
    unique([j["name"] for j in model["joints"]], "joint")
    coords = {}
    for j in model["joints"]:
        if j["parent"] not in segs + ["ground"] or j["child"] not in segs:
            fail(f"joint {j['name']}: unknown parent or child")
        for c in j["coordinates"]:
            if c["range"][0] > c["range"][1]:
                fail(f"coordinate {c['name']}: range min > max")
            coords[c["name"]] = j["name"]
        for key, t in j["spatial_transform"].items():
            if "coordinate" in t and coords.get(t["coordinate"]) != j["name"]:
                fail(f"joint {j['name']} {key}: coordinate {t['coordinate']} is not this joint's")
            if not any(t["axis"]):
                fail(f"joint {j['name']} {key}: zero axis")
    if len(coords) != 11 or set(coords) != set(COORDINATES.values()):
        fail(f"coordinates {sorted(coords)}")
    children = [j["child"] for j in model["joints"]]
    unique(children, "joint child")
    dependents = [c["dependent"] for c in model["couplings"]]
    unique(dependents, "coupling dependent")
    unique([c["name"] for c in model["couplings"]], "coupling")
    for c in model["couplings"]:
        if c["dependent"] not in coords or c["independent"] not in coords:
            fail(f"coupling {c['name']}: unknown coordinate")
    curve_names = [c["name"] for c in model["curves"]]
    unique(curve_names, "curve")
    for f in [c["function"] for c in model["curves"]]:
        check_function(f, "curve")
    for m in model["muscles"]:
        if len(m["path"]) < 2:
            fail(f"muscle {m['name']}: fewer than 2 path points")
        unique([p["name"] for p in m["path"]], f"muscle {m['name']} path point")
        for p in m["path"]:
            if p["segment"] not in segs:
                fail(f"{p['name']}: unknown segment {p['segment']}")
            if "active_when" in p and p["active_when"]["coordinate"] not in coords:
                fail(f"{p['name']}: unknown coordinate")
        for key in ("max_isometric_force", "optimal_fiber_length", "tendon_slack_length",
                    "max_contraction_velocity"):
            if not m[key] > 0:
                fail(f"muscle {m['name']}: {key} must be > 0")
        if not 0 <= m["pennation_angle"] < 90:
            fail(f"muscle {m['name']}: pennation_angle outside [0, 90) degrees")
        if any(ref not in curve_names for ref in m["curves"].values()):
            fail(f"muscle {m['name']}: unknown curve")
    muscle_names = {m["name"] for m in model["muscles"]}
    unique([g["name"] for g in model["groups"]], "group")
    for g in model["groups"]:
        unique(g["muscles"], f"group {g['name']} member")
        if not set(g["muscles"]) <= muscle_names:
            fail(f"group {g['name']}: unknown muscles {set(g['muscles']) - muscle_names}")
    unique([l["name"] for l in model["landmarks"]], "landmark")
    unique([m["name"] for m in model["markers"]], "marker")
    for m in model["markers"]:
        if m["segment"] not in segs:
            fail(f"marker {m['name']}: unknown segment {m['segment']}")
    for j in model["joints"]:
        for t in j["spatial_transform"].values():
            if "function" in t:
                check_function(t["function"], f"joint {j['name']}")
    for c in model["couplings"]:
        check_function(c["function"], f"coupling {c['name']}")


def check_function(f, where):
    if f["type"] == "spline":
        if len(f["x"]) < 2 or len(f["x"]) != len(f["y"]):
            fail(f"{where}: spline needs >= 2 knots and as many y as x")
        if any(b <= a for a, b in zip(f["x"], f["x"][1:])):
            fail(f"{where}: spline x not strictly increasing")
    if any(isinstance(v, float) and not math.isfinite(v) for v in f.get("x", []) + f.get("y", [])):
        fail(f"{where}: non-finite value")


# ---------------------------------------------------------------------------
# Kinematics of the generated model, to check the muscle groups
# (OpenSim conventions, as in docs/model-format.md; angles in the model are degrees)
# ---------------------------------------------------------------------------


def simm_spline(xs, ys):
    """Coefficients of OpenSim's SimmSpline (Forsythe-Malcolm-Moler); returns f(x)."""
    n = len(xs)
    x, y = list(xs), list(ys)
    if n == 2:
        slope = (y[1] - y[0]) / (x[1] - x[0])
        return lambda v: y[0] + slope * (v - x[0])
    b, c, d = [0.0] * n, [0.0] * n, [0.0] * n
    nm1, nm2 = n - 1, n - 2
    d[0] = x[1] - x[0]
    c[1] = (y[1] - y[0]) / d[0]
    for i in range(1, nm1):
        d[i] = x[i + 1] - x[i]
        b[i] = 2.0 * (d[i - 1] + d[i])
        c[i + 1] = (y[i + 1] - y[i]) / d[i]
        c[i] = c[i + 1] - c[i]
    b[0], b[nm1] = -d[0], -d[nm2]
    c[0] = c[nm1] = 0.0
    if n > 3:  # end conditions: third derivatives from divided differences
        c[0] = c[2] / (x[3] - x[1]) - c[1] / (x[2] - x[0])
        c[nm1] = c[nm2] / (x[nm1] - x[n - 3]) - c[n - 3] / (x[nm2] - x[n - 4])
        c[0] = c[0] * d[0] * d[0] / (x[3] - x[0])
        c[nm1] = -c[nm1] * d[nm2] * d[nm2] / (x[nm1] - x[n - 4])
    for i in range(1, n):
        t = d[i - 1] / b[i - 1]
        b[i] -= t * d[i - 1]
        c[i] -= t * c[i - 1]
    c[nm1] /= b[nm1]
    for i in range(nm2, -1, -1):
        c[i] = (c[i] - d[i] * c[i + 1]) / b[i]
    b[nm1] = (y[nm1] - y[nm2]) / d[nm2] + d[nm2] * (c[nm2] + 2.0 * c[nm1])
    for i in range(nm1):
        b[i] = (y[i + 1] - y[i]) / d[i] - d[i] * (c[i + 1] + 2.0 * c[i])
        d[i] = (c[i + 1] - c[i]) / d[i]
        c[i] *= 3.0
    c[nm1] *= 3.0
    d[nm1] = d[nm2]

    def f(v):
        if v < x[0]:
            return y[0] + b[0] * (v - x[0])      # linear extrapolation
        if v > x[nm1]:
            return y[nm1] + b[nm1] * (v - x[nm1])
        k = max(i for i in range(nm1) if x[i] <= v) if v < x[nm1] else nm2
        dx = v - x[k]
        return y[k] + dx * (b[k] + dx * (c[k] + dx * d[k]))
    return f


def evaluate(fn, v):
    if fn is None:
        return v
    kind = fn["type"]
    if kind == "constant":
        return fn["value"]
    if kind == "linear":
        return fn["slope"] * v + fn["intercept"]
    if kind == "spline":
        return simm_spline(fn["x"], fn["y"])(v)
    if kind == "multiplier":
        return fn["scale"] * evaluate(fn["function"], v)
    fail(f"unknown function {kind}")


def matmul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def matvec(a, v):
    return [sum(a[i][k] * v[k] for k in range(3)) for i in range(3)]


def axis_rotation(axis, angle):
    n = math.sqrt(sum(a * a for a in axis))
    x, y, z = (a / n for a in axis)
    c, s, t = math.cos(angle), math.sin(angle), 1 - math.cos(angle)
    return [[t * x * x + c, t * x * y - s * z, t * x * z + s * y],
            [t * x * y + s * z, t * y * y + c, t * y * z - s * x],
            [t * x * z - s * y, t * y * z + s * x, t * z * z + c]]


def frame_transform(frame):
    """(R, p) of a joint frame; orientation is body-fixed X-Y-Z in degrees."""
    o = [math.radians(v) for v in frame["orientation"]]
    r = matmul(matmul(axis_rotation([1, 0, 0], o[0]), axis_rotation([0, 1, 0], o[1])),
               axis_rotation([0, 0, 1], o[2]))
    return r, list(frame["translation"])


def compose(a, b):
    return matmul(a[0], b[0]), [pa + pb for pa, pb in zip(matvec(a[0], b[1]), a[1])]


def inverse(a):
    rt = [list(row) for row in zip(*a[0])]
    return rt, [-v for v in matvec(rt, a[1])]


def segment_poses(model, q):
    """Ground pose (R, p) of every segment for coordinate values q (file units)."""
    q = dict(q)
    for c in model["couplings"]:
        q[c["dependent"]] = evaluate(c["function"], q[c["independent"]])
    poses = {"ground": ([[1, 0, 0], [0, 1, 0], [0, 0, 1]], [0.0, 0.0, 0.0])}
    for j in model["joints"]:  # parents come before children in the file
        rot = [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
        trans = [0.0, 0.0, 0.0]
        for key in ("rotation1", "rotation2", "rotation3", "translation1", "translation2", "translation3"):
            t = j["spatial_transform"][key]
            if "coordinate" in t:
                v = evaluate(t.get("function"), q[t["coordinate"]])
            else:
                v = evaluate(t.get("function", {"type": "constant", "value": 0.0}), 0.0)
            if key.startswith("rotation"):
                rot = matmul(rot, axis_rotation(t["axis"], math.radians(v)))
            else:
                n = math.sqrt(sum(a * a for a in t["axis"]))
                trans = [p + v * a / n for p, a in zip(trans, t["axis"])]
        x_pf = frame_transform(j["frame_in_parent"])
        x_bm = frame_transform(j["frame_in_child"])
        poses[j["child"]] = compose(compose(poses[j["parent"]], compose(x_pf, (rot, trans))),
                                    inverse(x_bm))
    return poses


def path_length(model, muscle, q):
    poses = segment_poses(model, q)
    tol = math.degrees(1e-5)  # OpenSim's 1e-5 rad, in degrees
    points = []
    for p in muscle["path"]:
        if "active_when" in p:
            lo, hi = p["active_when"]["range"]
            if not lo - tol <= q[p["active_when"]["coordinate"]] <= hi + tol:
                continue
        r, o = poses[p["segment"]]
        points.append([a + b for a, b in zip(matvec(r, p["location"]), o)])
    return sum(math.dist(a, b) for a, b in zip(points, points[1:]))


def moment_arm(model, muscle, coordinate, pose):
    """r = -dL/dq in metres per radian, by central differences."""
    q = {c["name"]: 0.0 for j in model["joints"] for c in j["coordinates"]}
    q.update(pose)
    h = 1e-4  # degrees
    lo, hi = dict(q), dict(q)
    lo[coordinate] -= h
    hi[coordinate] += h
    dl = path_length(model, muscle, hi) - path_length(model, muscle, lo)
    return -dl / math.radians(2 * h)


def check_groups(model, verbose=False):
    """Each group member must have the group's moment-arm sign at every check pose."""
    muscles = {m["name"]: m for m in model["muscles"]}
    problems = []
    for group, coordinate, sign, members in GROUPS:
        for name in members:
            arms = [moment_arm(model, muscles[name], coordinate, pose) for pose in CHECK_POSES]
            if verbose:
                print(f"  {group:22s} {name:12s} " + " ".join(f"{1000 * r:+8.2f}" for r in arms) + " mm")
            if any(r * sign <= 0 for r in arms):
                problems.append(f"{group}: {name} has moment arms {arms} m about {coordinate}")
    if problems:
        fail("muscle groups disagree with the moment arms:\n  " + "\n  ".join(problems))


def moment_arm_table(model):
    """All muscles x the 7 independent coordinates at the check poses (mm), for the README."""
    coords = ["hip_flexion_r", "hip_adduction_r", "hip_rotation_r", "knee_angle_r",
              "ankle_angle_r", "subtalar_angle_r", "mtp_angle_r"]
    for pose in CHECK_POSES:
        print(f"pose {pose or 'neutral'}: moment arms r = -dL/dq in mm")
        print(f"  {'muscle':12s} " + " ".join(f"{c[:-2][:10]:>10s}" for c in coords))
        for m in model["muscles"]:
            print(f"  {m['name']:12s} " + " ".join(
                f"{1000 * moment_arm(model, m, c, pose):+10.2f}" for c in coords))


# ---------------------------------------------------------------------------
# YAML writer (a small subset of YAML: block mappings and sequences, flow
# collections when they fit on one line, plain or double-quoted strings)
# ---------------------------------------------------------------------------

LINE_WIDTH = 110
PLAIN = re.compile(r"^[A-Za-z_][A-Za-z0-9_.\-]*$")
RESERVED = {"true", "false", "null", "yes", "no", "on", "off", "y", "n", "~"}


def scalar(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if not math.isfinite(v):
            fail(f"non-finite number {v}")
        text = repr(v)
        # repr writes 1e-05; YAML 1.1 readers (PyYAML) need a dot in the mantissa
        # to see a float. Same digits, same value.
        mantissa, e, exponent = text.partition("e")
        if e and "." not in mantissa:
            text = f"{mantissa}.0e{exponent}"
        return text
    if isinstance(v, str):
        if PLAIN.match(v) and v.lower() not in RESERVED:
            return v
        return json.dumps(v)  # a JSON string is a valid double-quoted YAML scalar
    fail(f"cannot write {v!r}")


def flow(v):
    if isinstance(v, dict):
        return "{" + ", ".join(f"{k}: {flow(x)}" for k, x in v.items()) + "}"
    if isinstance(v, list):
        return "[" + ", ".join(flow(x) for x in v) + "]"
    return scalar(v)


def block(v, indent):
    """Lines for a mapping or sequence value at this indentation."""
    pad = " " * indent
    lines = []
    if isinstance(v, dict):
        for k, x in v.items():
            lines += entry(f"{pad}{k}:", x, indent)
    else:
        for x in v:
            lines += entry(f"{pad}-", x, indent, in_sequence=True)
    return lines


def is_flat(x):
    """A list of scalars, or a mapping of scalars and such lists. Written on one line
    as a list (knot vectors) or as a sequence item (coordinates, points, groups)."""
    if isinstance(x, list):
        return not any(isinstance(e, (dict, list)) for e in x)
    return all(not isinstance(e, dict) and (not isinstance(e, list) or is_flat(e)) for e in x.values())


def entry(head, x, indent, in_sequence=False):
    """Lines for `head value`: scalars, lists of scalars and short collections on one line."""
    text = flow(x)
    one_line = not isinstance(x, (dict, list)) or len(head) + 1 + len(text) <= LINE_WIDTH \
        or (isinstance(x, list) or in_sequence) and is_flat(x)
    if one_line:
        return [f"{head} {text}"]
    if in_sequence and isinstance(x, dict):
        # "- key: value" with the rest of the mapping aligned under the first key
        inner = block(x, indent + 2)
        return [f"{head} {inner[0].lstrip()}"] + inner[1:]
    return [head] + block(x, indent + 2)


SECTION_COMMENTS = {
    "segments": "Segments: BothLegs bodies and meshes; mass properties from gait2392 "
                "(the patella has none: it is massless and moved by the couplings).",
    "joints": "Joints: BothLegs CustomJoints. ground_pelvis is a weld (BothLegs' pelvis "
              "rotations rZ, rX, rY are dropped). Knee flexion is negative.",
    "couplings": "Patella coordinates as functions of the knee angle (BothLegs tp_*_con).",
    "curves": "The one BothLegs (Schutte 1993) curve set shared by all 43 muscles: x is "
              "normalized fiber length (active, passive) or tendon strain (tendon); y is force/F0.",
    "muscles": "The 43 muscles of Delp 1990, gait2392 names and order, BothLegs parameters and paths.",
    "landmarks": "Landmarks for surgery plans, at BothLegs path points or read off the bone meshes "
                 "(see README.md).",
    "markers": "Motion-capture markers: the pelvis and right-leg markers of OpenSim's gait2354 marker set "
               "(gait2354_Scale_MarkerSet.xml), in the same bone frames (see README.md).",
    "groups": "Muscle groups by primary action (see README.md).",
}


def header():
    bl, g = SOURCES["bothlegs"], SOURCES["gait2392"]
    return "\n".join([
        "# Delp et al. 1990 lower-extremity model, right leg with pelvis and patella.",
        "# Delp, Loan, Hoy, Zajac, Topp, Rosen: An interactive graphics-based model of the",
        "# lower extremity to study orthopaedic surgical procedures. IEEE TBME 37:757-767, 1990.",
        "#",
        "# Sources (via the JSON extraction in shared/reference/delp1990):",
        "#   geometry, joints, patella couplers, paths, muscle parameters and curves:",
        f"#     {bl[0]} @ {bl[2]}",
        f"#     {bl[1]}",
        "#   masses, mass centers and inertias (gait2392, Anderson and Pandy):",
        f"#     {g[0]} @ {g[2]}",
        f"#     {g[1]}",
        "#   motion-capture markers (gait2354 marker set):",
        f"#     {SOURCES['gait2354_markers'][0]} @ {SOURCES['gait2354_markers'][2]}",
        f"#     {SOURCES['gait2354_markers'][1]}",
        "#",
        "# Units: angles in degrees (converted from radians as rad*180/pi, not rounded),",
        "# lengths in meters, masses in kilograms, forces in newtons, time in seconds.",
        "# Axes: x anterior, y up, z lateral (right). Moment arm r = -dL/dq.",
        "#",
        "# GENERATED by tools/gen/delp1990_from_reference.py; do not edit by hand.",
        "# Provenance and choices: models/delp1990/README.md.",
        "",
    ])


def to_yaml(model):
    lines = [header()]
    for key, value in model.items():
        if key in SECTION_COMMENTS:
            lines.append("")
            lines += textwrap.wrap(SECTION_COMMENTS[key], 100, initial_indent="# ",
                                   subsequent_indent="# ")
        lines += entry(f"{key}:", value, 0)
    return "\n".join(lines) + "\n"


def reread_with_pyyaml(text, model):
    try:
        import yaml  # optional: only used for this check
    except ImportError:
        print("note: PyYAML not installed; skipped the re-read check")
        return
    if yaml.safe_load(text) != model:
        fail("the written YAML does not read back as the generated data")
    print("re-read with PyYAML: identical")


# ---------------------------------------------------------------------------


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--reference", default=DEFAULT_REFERENCE,
                        help=f"reference folder (default {DEFAULT_REFERENCE})")
    parser.add_argument("--output", default=DEFAULT_OUTPUT, help=f"output file (default {DEFAULT_OUTPUT})")
    parser.add_argument("--geometry", default=DEFAULT_GEOMETRY,
                        help=f"bone meshes, to check the mesh landmarks (default {DEFAULT_GEOMETRY})")
    parser.add_argument("--markers", default=DEFAULT_MARKERS,
                        help=f"OpenSim marker set the markers are copied from (default {DEFAULT_MARKERS})")
    parser.add_argument("--frames-model", default=DEFAULT_FRAMES_MODEL,
                        help=f"the model the marker set belongs to, to check its frames (default {DEFAULT_FRAMES_MODEL})")
    parser.add_argument("--moment-arms", action="store_true",
                        help="also print the group checks and a moment-arm table")
    args = parser.parse_args(argv)
    try:
        model = build_model(args.reference, args.markers)
        check_structure(model)
        check_marker_frames(model, args.frames_model)
        check_mesh_landmarks(args.geometry)
        if args.moment_arms:
            print("group checks (moment arm at each check pose):")
        check_groups(model, verbose=args.moment_arms)
        if args.moment_arms:
            moment_arm_table(model)
        text = to_yaml(model)
        reread_with_pyyaml(text, model)
    except KeyError as e:
        print(f"error: missing key {e} in the reference data", file=sys.stderr)
        return 1
    except (GenerationError, OSError, ValueError, ET.ParseError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 1
    os.makedirs(os.path.dirname(os.path.abspath(args.output)), exist_ok=True)
    tmp = args.output + ".tmp.gen"
    with open(tmp, "w", encoding="utf-8", newline="\n") as f:
        f.write(text)
    os.replace(tmp, args.output)
    points = sum(len(m["path"]) for m in model["muscles"])
    print(f"wrote {args.output}: {len(model['segments'])} segments, {len(model['joints'])} joints, "
          f"{len(model['couplings'])} couplings, {len(model['muscles'])} muscles, {points} path points, "
          f"{len(model['landmarks'])} landmarks, {len(model['markers'])} markers, {len(model['groups'])} groups")
    return 0


if __name__ == "__main__":
    sys.exit(main())
