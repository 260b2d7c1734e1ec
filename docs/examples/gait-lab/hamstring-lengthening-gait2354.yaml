# Hamstring lengthening for a gait2354 subject (OpenSim's subject01), for the
# worked example in docs/gait-lab.md.
#
# gait2354 has no semimembranosus or semitendinosus: its one biarticular
# hamstring, bifemlh_r, has the path of the biceps femoris long head and a
# maximum isometric force of 2700 N, about the sum of gait2392's three
# (bifemlh_r 896 N + semimem_r 1288 N + semiten_r 410 N = 2594 N). So here the
# lengthening of "the hamstrings" is a 2 cm lengthening of bifemlh_r's tendon,
# the amount of models/delp1990/surgeries/hamstring-lengthening.yaml (which
# lengthens semimem_r and semiten_r, the muscles gait2392 and delp1990 have).
sinew_surgery_plan: 1
name: hamstring-lengthening-gait2354
description: >-
  The hamstrings (gait2354's lumped bifemlh_r) lengthened 2 cm at the tendon.
operations:
  - op: lengthen_tendon
    muscles: [bifemlh_r]
    amount: 2 cm
