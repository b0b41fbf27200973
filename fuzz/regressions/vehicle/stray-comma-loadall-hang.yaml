, -0.100]
    LCA_B:    [-0.220, 0.300, -0.090]
    LCA_U:    [ 0.010, 0.690, -0.140]
    UCA_F:    [ 0.100, 0.470,  0.215]
    UCA_B:    [-0.120, 0.470,  0.195]
    UCA_U:    [-0.020, 0.640,  0.160]
    TIEROD_C: [ 0.140, 0.360, -0.050]
    TIEROD_U: [ 0.130, 0.650, -0.080]
    SPRING_C: [-0.020, 0.520,  0.380]
    SPRING_A: [ 0.000, 0.600, -0.125]
  # tie_rod_length follows from TIEROD_C and TIEROD_U.
  alignment: {toe_deg: 0.1, camber_deg: -0.5}
  lca_rotation_range_deg: 12          # deg each way from des,  0.24], inertia: {ixx: 380,  iyy: 1500, izz: 1650}}
  lca:       {mass: 4.5,  cg: [-0.02, 0.52, -0.11], inertia: {ixx: 0.05, iyy: 0.03, izz: 0.07}}
  uca:    g·m² about the CG in chassis axes.
bodies:
  chassis:   {mass: 1050, cg: [-1.00, 0.00,  0.24], inertia: {ixx: 380,  iyy: 1500, izz: 1650}}
  lca:      # A .naond, differently shaped car for steercal (issue 6)eercal (issue 6): a compae: steercal reference mid-size car
hardpoi# A second, differently shaped car f for steercal (issue6 ): a compact with a shorter wheelbase
#2.45 m), narrower trre +wheelers the car to the LEFT (the reference
#