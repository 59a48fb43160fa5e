# MEPaM, the Monash Epicyclic Parallel Manipulator (Abeywardena & Chen,
# Multibody System Dynamics 2016), with the values of mepam-model.md
# sections 2 and 7 (paper Tables 1 and 2). Format: interfaces.md section 1.
# Units: m, rad, kg, kg m^2. Inertias are about each body's frame ORIGIN.
name: mepam
gravity: [0, 0, -9.81]

constants:
  c0: sqrt(2)
  c1: c0 + sin(c0)
  c2: c1 + sin(c1)
  c3: c2 + sin(c2)
  c4: c3 + sin(c3)
  c5: c4 + sin(c4)
  c6: c5 + sin(c5)
  c7: c6 + sin(c6)
  c8: c7 + sin(c7)
  c9: c8 + sin(c8)
  c10: c9 + sin(c9)
  c11: c10 + sin(c10)
  c12: c11 + sin(c11)
  c13: c12 + sin(c12)
  c14: c13 + sin(c13)
  c15: c14 + sin(c14)
  c16: c15 + sin(c15)
  c17: c16 + sin(c16)
  c18: c17 + sin(c17)
  c19: c18 + sin(c18)
  c20: c19 + sin(c19)
  c21: c20 + sin(c20)
  c22: c21 + sin(c21)
  c23: c22 + sin(c22)
  c24: c23 + sin(c23)
  c25: c24 + sin(c24)
  c26: c25 + sin(c25)
  c27: c26 + sin(c26)
  c28: c27 + sin(c27)
  c29: c28 + sin(c28)
  c30: c29 + sin(c29)
  c31: c30 + sin(c30)
  c32: c31 + sin(c31)
  c33: c32 + sin(c32)
  c34: c33 + sin(c33)
  c35: c34 + sin(c34)
  c36: c35 + sin(c35)
  c37: c36 + sin(c36)
  c38: c37 + sin(c37)
  c39: c38 + sin(c38)
  # Table 1 (KK notation: the paper's a_j is d, its d_j is r).
  wz: 0.11      # b_1i = w_zi: height of the motor axes above the base
  wx: 0         # d_1i = w_xi
  r1: 0.167     # r_1i = r_i: radial offset of the motor axes
  d1: 0.137     # d_2i = d_1i: lever arm A
  d2: 0.1375    # d_3i = d_2i: lever arm B
  # Eq. 5: vertices of the platform on a circle of radius d3, psi_2 = psi_3 = pi/6.
  d3: 0.052
  psi: pi/6

limits:
  leg_condition: 1e-6
  parallel_condition: 1e6

# Each leg: R (beta_ia, active) - R (beta_ib, active) - P (l_i, passive),
# ending at the spherical joint at the platform vertex.
# motors: theta_ia = beta_ia, theta_ib = beta_ia + beta_ib (Eq. 1).
# range of l: trajectories A and B keep l in [0.068, 0.197] (0.115 at home).
legs:
  - name: "1"
    elbow: 1
    motors: [[1, 0], [1, 1]]
    joints:
      - {type: R, active: true, gamma: pi/2, b: wz, alpha: pi/2, d: wx, r: r1}
      - {type: R, active: true, d: d1}
      - {type: P, active: false, alpha: pi, d: d2, range: [0.0, 0.25]}
    bodies:   # Table 2, J in 1e-6 kg m^2
      - {J: [[2.851e-6, 0, -0.7160e-6], [0, 196.5e-6, 0], [-0.7160e-6, 0, 199.0e-6]],
         ms: [0.0021, 0, -5.913e-6], m: 0.0415}
      - {J: [[25.28e-6, 2.961e-6, 15.32e-6], [2.961e-6, 266.6e-6, -0.0150e-6], [15.32e-6, -0.0150e-6, 243.6e-6]],
         ms: [0.0023, 3.906e-5, -4.576e-4], m: 0.0544}
      - {J: [[524.9e-6, 0, 0], [0, 524.9e-6, 0], [0, 0, 0.1970e-6]],
         ms: [0, 0, -3.94e-3], m: 0.0394}
  - name: "2"
    elbow: 1
    motors: [[1, 0], [1, 1]]
    joints:
      - {type: R, active: true, gamma: 7*pi/6, b: wz, alpha: pi/2, d: wx, r: r1}
      - {type: R, active: true, d: d1}
      - {type: P, active: false, alpha: pi, d: d2, range: [0.0, 0.25]}
    bodies:   # Table 2 (the legs share these values)
      - {J: [[2.851e-6, 0, -0.7160e-6], [0, 196.5e-6, 0], [-0.7160e-6, 0, 199.0e-6]],
         ms: [0.0021, 0, -5.913e-6], m: 0.0415}
      - {J: [[25.28e-6, 2.961e-6, 15.32e-6], [2.961e-6, 266.6e-6, -0.0150e-6], [15.32e-6, -0.0150e-6, 243.6e-6]],
         ms: [0.0023, 3.906e-5, -4.576e-4], m: 0.0544}
      - {J: [[524.9e-6, 0, 0], [0, 524.9e-6, 0], [0, 0, 0.1970e-6]],
         ms: [0, 0, -3.94e-3], m: 0.0394}
  - name: "3"
    elbow: 1
    motors: [[1, 0], [1, 1]]
    joints:
      - {type: R, active: true, gamma: 11*pi/6, b: wz, alpha: pi/2, d: wx, r: r1}
      - {type: R, active: true, d: d1}
      - {type: P, active: false, alpha: pi, d: d2, range: [0.0, 0.25]}
    bodies:   # Table 2
      - {J: [[2.851e-6, 0, -0.7160e-6], [0, 196.5e-6, 0], [-0.7160e-6, 0, 199.0e-6]],
         ms: [0.0021, 0, -5.913e-6], m: 0.0415}
      - {J: [[25.28e-6, 2.961e-6, 15.32e-6], [2.961e-6, 266.6e-6, -0.0150e-6], [15.32e-6, -0.0150e-6, 243.6e-6]],
         ms: [0.0023, 3.906e-5, -4.576e-4], m: 0.0544}
      - {J: [[524.9e-6, 0, 0], [0, 524.9e-6, 0], [0, 0, 0.1970e-6]],
         ms: [0, 0, -3.94e-3], m: 0.0394}

platform:
  vertices:   # Eq. 5, in the platform frame P
    - [d3, 0, 0]
    - [-d3*sin(psi), d3*cos(psi), 0]
    - [-d3*sin(psi), -d3*cos(psi), 0]
  body:       # Table 2, J in 1e-6 kg m^2, ms in 1e-6 kg m
    J: [[34.16e-6, -0.0500e-6, -0.0070e-6], [-0.0500e-6, 34.10e-6, 0.0160e-6], [-0.0070e-6, 0.0160e-6, 63.13e-6]]
    ms: [3.723e-6, -6.101e-6, 33.97e-6]
    m: 0.0809

# Reference pose [px, py, pz, phi1, phi2, phi3] (Sect. 6.2: trajectories oscillate about it).
home: [0, 0, 0.26, 0, 0, 0]
