# Muscles for the URDF leg (leg.urdf): a muscle overlay in the native muscle
# syntax (docs/model-format.md), naming the URDF's links as segments and its
# joints as coordinates. Straight lines between origin, via and insertion
# points placed after Delp et al. 1990; parameters from its Table 1.
sinew_model: 1
units: {angle: degrees, length: meters, mass: kilograms, force: newtons, time: seconds}
muscles:
  - name: rect_fem_r
    max_isometric_force: 779
    optimal_fiber_length: 0.084
    tendon_slack_length: 0.346
    pennation_angle: 5
    path:
      - {name: origin, segment: pelvis, location: [-0.0295, -0.0311, 0.0968]}
      - {name: over_knee, segment: femur_r, location: [0.06, -0.41, 0.002]}
      - {name: insertion, segment: tibia_r, location: [0.039, -0.082, 0.002]}
  - name: vas_int_r
    max_isometric_force: 1365
    optimal_fiber_length: 0.087
    tendon_slack_length: 0.136
    pennation_angle: 3
    path:
      - {name: origin, segment: femur_r, location: [0.029, -0.192, 0.031]}
      - {name: over_knee, segment: femur_r, location: [0.06, -0.41, 0.002]}
      - {name: insertion, segment: tibia_r, location: [0.039, -0.082, 0.002]}
  - name: bifemlh_r
    max_isometric_force: 717
    optimal_fiber_length: 0.109
    tendon_slack_length: 0.341
    pennation_angle: 0
    path:
      - {name: origin, segment: pelvis, location: [-0.126, -0.103, 0.069]}
      - {name: insertion, segment: tibia_r, location: [-0.03, -0.036, 0.029]}
  - name: med_gas_r
    max_isometric_force: 1113
    optimal_fiber_length: 0.045
    tendon_slack_length: 0.408
    pennation_angle: 17
    path:
      - {name: origin, segment: femur_r, location: [-0.019, -0.393, -0.024]}
      - {name: insertion, segment: foot_r, location: [-0.05, -0.04, -0.005]}
  - name: soleus_r
    max_isometric_force: 2839
    optimal_fiber_length: 0.03
    tendon_slack_length: 0.268
    pennation_angle: 25
    path:
      - {name: origin, segment: tibia_r, location: [-0.0024, -0.1533, 0.0071]}
      - {name: insertion, segment: foot_r, location: [-0.05, -0.04, -0.005]}
  - name: tib_ant_r
    max_isometric_force: 603
    optimal_fiber_length: 0.098
    tendon_slack_length: 0.223
    pennation_angle: 5
    path:
      - {name: origin, segment: tibia_r, location: [0.0179, -0.1624, 0.0115]}
      - {name: retinaculum, segment: tibia_r, location: [0.0329, -0.3951, -0.0177]}
      - {name: insertion, segment: foot_r, location: [0.1166, 0.0178, -0.0305]}
groups:
  - {name: knee_extensors, muscles: [rect_fem_r, vas_int_r]}
  - {name: plantarflexors, muscles: [med_gas_r, soleus_r]}
