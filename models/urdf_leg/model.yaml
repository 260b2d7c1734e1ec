# The URDF leg with its muscles: the skeleton is leg.urdf, the muscles come
# from the overlay muscles.yaml (docs/model-format.md, "skeleton and include").
sinew_model: 1
name: urdf_leg
credits: "A right leg written as URDF, muscles after Delp et al. 1990 (models/urdf_leg/README.md)"
skeleton: leg.urdf
include: [muscles.yaml]
