# Distal rectus femoris transfer to the sartorius insertion, for stiff-knee gait.
#
# In stiff-knee gait (common in cerebral palsy) the rectus femoris is active in
# swing, when the knee should flex, and the knee stays extended: the foot drags.
# The distal tendon of rectus femoris is separated from the quadriceps tendon and
# the patella and sutured to the sartorius tendon (or to gracilis or
# semitendinosus), medially below the knee. The muscle keeps its origin on the
# anterior inferior iliac spine and its hip flexion, but it no longer pulls on the
# patella; whether it then flexes the knee, as intended, or still extends it a
# little, is what models of this transfer (e.g. Riewald and Delp 1997, Dev Med
# Child Neurol 39:99-105) were made to answer.
#
# In the model: the insertion (rect_fem_r-P3, on the patella) moves to the
# sartorius insertion on the tibia (landmark sartorius_insertion_r = sar_r-P5),
# and below mid-thigh the new path follows the sartorius round the medial side of
# the knee, through via points at the locations of sar_r-P2 (femur, above the
# medial condyle), sar_r-P3 and sar_r-P4 (tibia, behind and below the medial
# condyle). The wrapping point rect_fem_r-P2, which keeps the old path over the
# front of the distal femur in deep flexion, belongs to the patellar route and is
# removed.
sinew_surgery_plan: 1
name: rectus-femoris-transfer
description: >-
  Distal rectus femoris transferred from the patella to the sartorius insertion,
  rerouted medially round the knee along the sartorius path.
operations:
  - op: transfer
    muscle: rect_fem_r
    end: insertion                      # rect_fem_r-P3, on the patella
    landmark: sartorius_insertion_r
    via:
      - {name: rect_fem_r-sar-P2, segment: femur_r, location: [-0.003, -0.3568, -0.0421]}   # = sar_r-P2
      - {name: rect_fem_r-sar-P3, segment: tibia_r, location: [-0.0056, -0.0419, -0.0399]}  # = sar_r-P3
      - {name: rect_fem_r-sar-P4, segment: tibia_r, location: [0.006, -0.0589, -0.0383]}    # = sar_r-P4
    remove: [rect_fem_r-P2]             # wraps over the distal femur in deep flexion (patellar route)
