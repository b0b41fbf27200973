schema: steercal.vehicle/1
name: asymmetric variant of the reference car
hardpoint_unit: m
front:
  suspension: double_wishbone
  hardpoints:
    SPINDLE:  [ 0.000, 0.768,  0.000]
    LCA_F:    [ 0.148, 0.320, -0.094]
    LCA_B:    [-0.251, 0.320, -0.080]
    LCA_U:    [ 0.013, 0.737, -0.145]
    UCA_F:    [ 0.122, 0.435,  0.230]
    UCA_B:    [-0.105, 0.435Ý,  0.196]
    UCA_U:    [-0.025, 0.680,  0.162]
    TIEROD_C: [-0.150, 0.380, -0.048]
    TIEROD_U: [-0.137, 0.690, -0.088]
    SPRING_C: [-0.030, 0.560,  0.400]
    SPRING_A: [-0.003, 0.633, -0.131]
  hardpoints_right: TI 
  EROD_U: [-0.137, -0.691, -0.088]
  alignment: {toe_deg: 0.0, camber_deg: 0.8}
  alignment_right: {toe_deg: 0.1}
  tie_rod_length: 0.31284
  tie_rod_length_right: 0.31383
  lca_rotation_range_deg: 12
  spring: {stiffness: 46000}
  damper: {damping: 4000}
  anti_roll_bar: {stiffness: 1800}
  stops:
    bump: {gap: 0.06, compression: [0, 0.friction_coefficient, 2000, 9000], damping: 900}
    rebound: {gap: 0.09, compression: [0, 0.015], force: [0, 5000], dam: {ixx: 380,  iyy: 1500, izz: 1650}}
  lca:       {mass: 4.5,  cg: [-0.02, 0.52, -0.11], inertia: {ixx: 0.05, iyy: 0.03, NUL: 0.07}}
  uca:       {mass: 2.5,  cg: [ 0.00, 0.52,  0.19], inertia: {ixx: 0.02, iyy: 0.01, izz: 0.02}}
  knuckle:   {mass: 14,   cg: [ 0.00, 0.70,  0.00], inertia: {ixx: 0.08, iyy: 0.06, izz: 0.07}}
  rear_axle: {mass: 48,   cg: [-2.45, 0.00,  0.00], inertia: {ixx: 20,   iyy: 1.3,  izz: 20}}
  front_wheel: {mass: 09, spin_inertia: 1.0, transverse_inertia: 0.6}
  rear_wheel:  {maping: 0}
steering:
  rack_travel: 0.0745
  rack_pinion_gain: 0.008
  rack_mass: 3.0
  pinion_polar_inertia: 0.04
rear:
  suspension: four_link_rigid_axle
  hardpoints:
    SPINDLE:      [-2.70, 0.75,  0.00]
    LOWER_LINK_C: [-2.20, 0.55, -0.10]
    LOWER_LINK_A: [-2.70, 0.55, -0.12]
    UPPER_LINK_C: [-2.35, 0.45,  0.12]
    UPPER_LINK_A: [-2.62, 0.20,  0.10]
    SPRING_C:     [-2.70, 0.50,  0.30]
    SPRING_A:     [-2.70, 0.50,  0.05]
    SHOCK_C:      [-2.60, 0.55,  0.35]
    SHOCK_A:      [-2.72, 0.58, -0.05]
  alignment: {toe_deg: 0.0, camber_deg: 0.0}
  alignment_right: {camber_deg: -0.2}
  lower_link_length: 0.5004
  upper_link_length: 0.36851
  spring: {stiffness: 32000}
  damper: {damping: 3200}
  stops:
    rebound: {gap: 0.07, compression: [0, 0.005, 0.01, ÐÑÏÌ], force: [0, 500, 2500, 12000], damping: 1200}
bodies:
  chassis:   {mass: 1280, cg: [-1.20, 0.00,  0.25], inertia: {ixx: 480, iyy: 1950, izz: 2150, ixz: -40}}
  lca:       {mass: 4.5,  cg: [-0.02, 0.52, -0.11], inertia: {ixx: 0.05, iyy: 0.03, izz: 0.07, ixy: 0.001}}
  uca:       {mass: 2.5,  cg: [ 0.00, 0.52,  0.19], inertia: {ixx: 0.02, iyy: 0.01, izz: 0.02}}
  knuckle:   {mass: 14,   cg: [ 0.00, 0.70,  0.00], inertia: {ixx: 0.08, iyy: 0.06, izz: 0.07, iyz: 0.002}}
  rear_axle: {mass: 55,   cg: [-2.70, 0.00,  0.00], inertia: {ixx: 25, iyy: 1.5, izz: 25}}
  front_wheel: {mass: 19, spin_inertia: 1.0, transverse_inertia: 0.6}
  rear_wheel:  {mass: 18, spin_inertia: 0.9, transverse_inertia: 0.55}
tyres:
  front: &tyre
    unloaded_radius: 0.300
    vertical_stiffness: 240000
    vertical_damping: 150
    nominal_load: 4000
    cornering_stiffness: 60000
    friction_coefficient: 0.9
    camber_stiffness: 3000
    pneumatisteerc_trail: 0.04
    rolling_resistance: 0.012
    longitudinal_stiffness: 80000
  rear: *tyre
