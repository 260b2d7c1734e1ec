# Delp 1990 right leg standing on a floor: models/delp1990 (read whole as the
# skeleton: segments, joints, muscles, markers) with the weld of ground_pelvis
# replaced by a pelvis free in the sagittal plane (tilt, fore-aft and vertical
# translation, as gait10dof18musc's planar pelvis: a single leg free in all six
# directions would topple sideways off its one foot), and four Hunt-Crossley
# contact spheres on the foot against a floor half-space at y = 0.
#
# Spheres: heel, first and fifth metatarsal heads on calcn_r, toe on toes_r,
# at OpenSim's DynamicJumperModel places (opensim-models Models/Jumper, the same
# gait2392 foot), radius 0.02 m with the centres raised 0.01 m so that the
# spheres' lowest points lie where the jumper's 0.01 m spheres' do. Material:
# the jumper's (stiffness 1e8, dissipation 0.5, friction 0.9/0.9/0.6,
# transition velocity 0.1 m/s). The pelvis starts 1.5 cm above contact.
#
# Without muscle control the passive leg buckles at the knee and the pelvis
# falls; with its joints held (leg_held.mot prescribes them at 0) it stands:
#   sinew simulate delp1990_standing --prescribe models/delp1990_standing/leg_held.mot --duration 2 --out run
# (pelvis at 0.944 m after 2 s, feet 3 mm into the floor at most).
# Format: docs/model-format.md ("Contact and force elements").

sinew_model: 1
name: delp1990_right_leg_standing
skeleton: ../delp1990/model.yaml
units: {angle: degrees, length: meters, mass: kilograms, force: newtons, time: seconds}

joints:
  - name: ground_pelvis
    parent: ground
    child: pelvis
    frame_in_parent: {translation: [0.0, 0.0, 0.0], orientation: [0.0, 0.0, 0.0]}
    frame_in_child: {translation: [0.0, 0.0, 0.0], orientation: [0.0, 0.0, 0.0]}
    coordinates:
      - {name: pelvis_tilt, motion: rotational, default: 0.0, range: [-90.0, 90.0], clamped: false, locked: false}
      - {name: pelvis_tx, motion: translational, default: 0.0, range: [-5.0, 5.0], clamped: false, locked: false}
      - {name: pelvis_ty, motion: translational, default: 0.96, range: [-1.0, 2.0], clamped: false, locked: false}
    spatial_transform:
      rotation1: {axis: [0.0, 0.0, 1.0], coordinate: pelvis_tilt}
      rotation2: {axis: [1.0, 0.0, 0.0]}
      rotation3: {axis: [0.0, 1.0, 0.0]}
      translation1: {axis: [1.0, 0.0, 0.0], coordinate: pelvis_tx}
      translation2: {axis: [0.0, 1.0, 0.0], coordinate: pelvis_ty}
      translation3: {axis: [0.0, 0.0, 1.0]}

contact_geometry:
  - {name: floor, type: half_space, segment: ground, location: [0.0, 0.0, 0.0], orientation: [0.0, 0.0, -90.0]}
  - {name: heel_r, type: sphere, segment: calcn_r, location: [0.0, 0.01, -0.005], radius: 0.02}
  - {name: metatarsal1_r, type: sphere, segment: calcn_r, location: [0.185, 0.01, -0.0275], radius: 0.02}
  - {name: metatarsal5_r, type: sphere, segment: calcn_r, location: [0.1425, 0.01, 0.041], radius: 0.02}
  - {name: toe_r, type: sphere, segment: toes_r, location: [0.071, 0.012, 0.014], radius: 0.02}

force_elements:
  - name: foot_floor_r
    type: hunt_crossley
    transition_velocity: 0.1
    contact_parameters:
      - {geometry: [floor, heel_r, metatarsal1_r, metatarsal5_r, toe_r], stiffness: 1.0e8, dissipation: 0.5, static_friction: 0.9, dynamic_friction: 0.9, viscous_friction: 0.6}
