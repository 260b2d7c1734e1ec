# Achilles tendon lengthening with an anterior transfer of the tibialis posterior.
#
# The combined procedure Delp et al. (1990) simulated (their Figure 9), as done for
# a spastic equinovarus foot: the foot is held in plantarflexion (equinus) by a
# contracted triceps surae and turned in (varus) by an overactive tibialis posterior.
#
# 1. Achilles tendon lengthening (e.g. a Z-lengthening or a triple hemisection):
#    the common tendon of soleus and both gastrocnemius heads is made 1 cm longer.
#    In the model, their tendon slack length grows by 1 cm, so the fibres reach
#    their optimal length further into dorsiflexion, and the plantarflexion moment
#    the triceps can develop drops, most in plantarflexion, where the fibres are
#    already short (by about half at neutral, knee extended, in this model).
# 2. Anterior transfer of the tibialis posterior through the interosseous membrane:
#    its tendon is detached from the navicular tuberosity, withdrawn above the
#    medial malleolus, passed forward through a window in the interosseous membrane
#    about 5 cm above the ankle, and led under the extensor retinaculum to the
#    dorsum of the foot at the base of the third metatarsal. It no longer runs
#    behind the medial malleolus, so its two posterior-malleolar via points are
#    removed. The muscle that plantarflexed and inverted the foot now dorsiflexes it
#    (moment arm about ankle_angle_r -11 mm before, +40 mm after, at neutral, like
#    tibialis anterior); inserting just lateral of the midline of the foot, it everts
#    a little (about subtalar_angle_r +20 mm before, -13 mm after, like extensor
#    digitorum longus) instead of inverting.
#
# The landmarks (models/delp1990/README.md, Landmarks): interosseous_window_r and
# third_metatarsal_base_dorsum_r are read off the bone meshes; extensor_retinaculum_r
# is where extensor digitorum longus crosses the ankle in the reference model.
sinew_surgery_plan: 1
name: achilles-lengthening-tp-transfer
description: >-
  Achilles tendon lengthened 1 cm (soleus and both gastrocnemius heads), and the
  tibialis posterior transferred from the navicular, through the interosseous
  membrane, to the dorsum of the foot at the base of the third metatarsal.
operations:
  - op: lengthen_tendon
    muscles: [soleus_r, med_gas_r, lat_gas_r]
    amount: 1 cm
  - op: transfer
    muscle: tib_post_r
    end: insertion                      # tib_post_r-P4, on the navicular tuberosity
    landmark: third_metatarsal_base_dorsum_r
    via:                                # from the origin side towards the new insertion
      - {name: tib_post_r-interosseous, landmark: interosseous_window_r}
      - {name: tib_post_r-retinaculum, landmark: extensor_retinaculum_r}
    remove: [tib_post_r-P2, tib_post_r-P3]   # behind the medial malleolus, and under it on the calcaneus
