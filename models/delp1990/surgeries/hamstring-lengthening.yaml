# Medial hamstring lengthening, for crouch gait.
#
# In crouch gait (cerebral palsy) the knees stay flexed through stance; short or
# spastic hamstrings are held responsible, and they are lengthened surgically:
# the semitendinosus tendon by a Z-lengthening (or tenotomy), the semimembranosus
# by fractional lengthening of its aponeurosis. The lateral hamstring (biceps
# femoris long head) is usually spared and lengthened only when the knee flexion
# contracture persists after the medial release, so it is left unchanged here.
#
# How much: 2 cm for both. Enough to matter: semimembranosus has a short fibre
# beside a long tendon (lTs = 0.359 m, l0 = 0.080 m), so 2 cm is 25 % of its optimal
# fibre length and moves its force-length operating range a long way; for
# semitendinosus (lTs = 0.262 m, l0 = 0.201 m) it is 10 %. Delp et al. (1990,
# Figures 10 and 11) relate how sensitive a muscle is to such a change to lTs/l0 and
# to its moment arm (`sinew sensitivity` computes both). And not more: the muscles must
# still extend the hip and flex the knee, and a lengthening beyond what the
# contracture needs is what the simulation is meant to warn against. Edit the amount
# to explore.
#
# Expected effect: less passive knee-flexion moment with the hip flexed and the knee
# extended, and active hamstring force shifted to longer lengths (more hip flexion,
# more knee extension).
sinew_surgery_plan: 1
name: hamstring-lengthening
description: >-
  Medial hamstrings (semimembranosus and semitendinosus) lengthened 2 cm;
  biceps femoris long head unchanged.
operations:
  - op: lengthen_tendon
    muscles: [semimem_r, semiten_r]
    amount: 2 cm
