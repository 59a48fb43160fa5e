# The Gough-Stewart platform (6-UPS) of general-legs.md section 4. Format:
# interfaces.md section 1 and general-legs.md section 1. Units: m, rad, kg, kg m^2.
#
# Geometry. U centres A_i on a circle of radius 0.35 m in the base plane z = 0,
# S centres B_i on a circle of radius 0.20 m in the platform plane, leg i joining
# A_i (azimuth -15, 15, 105, 135, 225, 255 deg) to B_i (-50, 50, 70, 170, 190,
# 290 deg); home pose p = (0, 0, 0.45), B_R_P = I.
#
# KK parameters of leg i (frame 0 = B), from its home direction u_i =
# (p + B_i - A_i) / |p + B_i - A_i| = cos(e_i) h_i + sin(e_i) z, h_i horizontal:
#   joint 1, R (U, first axis): gamma = atan2(h_i.y, h_i.x), alpha = pi/2, so that
#     z_1 = (sin gamma, -cos gamma, 0) is horizontal and perpendicular to the leg;
#     d = A_i . h_i and r = A_i . z_1 put the origin of frame 1 on A_i;
#   joint 2, R (U, second axis): gamma = e_i, alpha = -pi/2, d = 0: z_2 meets z_1
#     at A_i, perpendicular to it and to the leg, and x_2 = u_i at q_1 = q_2 = 0,
#     so both U angles are 0 at home;
#   joint 3, P (active): gamma = pi/2, alpha = pi/2: z_3 = x_2, along the leg;
#     its variable r is the leg length U to S (origin of frame 3 = S, tip 0),
#     range [0.30, 0.65] m.
# The numbers below are those formulas evaluated in double precision (17 digits).
#
# Bodies, each about its KK frame origin in that frame (parallel-axis theorem
# J = J_c + m (|c|^2 1 - c c^T), ms = m c, c the centre of mass):
#   U cross: massless (null).
#   cylinder (body 2, frame 2, x_2 along the leg): uniform tube, m = 1.2 kg,
#     L = 0.30 m, outer radius 0.03, inner 0.015, c = (0.15, 0, 0):
#     J_c = diag(m (Ro^2 + Ri^2) / 2, m (3 (Ro^2 + Ri^2) + L^2) / 12, same)
#         = diag(6.75e-4, 9.3375e-3, 9.3375e-3); J = diag(6.75e-4, 0.0363375, 0.0363375).
#   rod (body 3, frame 3, z_3 along the leg, origin at S): uniform solid rod,
#     m = 0.6 kg, L = 0.30 m, radius 0.015, c = (0, 0, -0.15):
#     J_c = diag(m (3 r^2 + L^2) / 12, same, m r^2 / 2) = diag(4.53375e-3, 4.53375e-3, 6.75e-5);
#     J = diag(0.01803375, 0.01803375, 6.75e-5).
#   platform: uniform disc, m = 5 kg, radius 0.25, thickness 0.02, centre of mass
#     at P's origin: J = diag(m (3 R^2 + h^2) / 12, same, m R^2 / 2).
name: gough_stewart   # an identifier: the generated code's namespace
gravity: [0, 0, -9.81]
constants:
  tube_J: 0.0363375
  rod_J: 0.01803375
legs:
  - name: "1"   # U at -15 deg, S at -50 deg; home length 0.500319 m
    joints:
      - {type: R, active: false, gamma: -2.8511552590888987, alpha: pi/2, d: -0.29797363848697533, r: -0.1836074910422592}
      - {type: R, active: false, gamma: 1.118456428411701, alpha: -pi/2}
      - {type: P, active: true, gamma: pi/2, alpha: pi/2, range: [0.30, 0.65]}
    bodies:
      - null
      - {J: [[6.75e-4, 0, 0], [0, tube_J, 0], [0, 0, tube_J]], ms: [0.18, 0, 0], m: 1.2}
      - {J: [[rod_J, 0, 0], [0, rod_J, 0], [0, 0, 6.75e-5]], ms: [0, 0, -0.09], m: 0.6}
  - name: "2"   # U at 15 deg, S at 50 deg; home length 0.500319 m
    joints:
      - {type: R, active: false, gamma: 2.8511552590888987, alpha: pi/2, d: -0.29797363848697533, r: 0.1836074910422592}
      - {type: R, active: false, gamma: 1.118456428411701, alpha: -pi/2}
      - {type: P, active: true, gamma: pi/2, alpha: pi/2, range: [0.30, 0.65]}
    bodies:
      - null
      - {J: [[6.75e-4, 0, 0], [0, tube_J, 0], [0, 0, tube_J]], ms: [0.18, 0, 0], m: 1.2}
      - {J: [[rod_J, 0, 0], [0, rod_J, 0], [0, 0, 6.75e-5]], ms: [0, 0, -0.09], m: 0.6}
  - name: "3"   # U at 105 deg, S at 70 deg; home length 0.500319 m
    joints:
      - {type: R, active: false, gamma: -0.7567601566957031, alpha: pi/2, d: -0.2979736384869754, r: -0.18360749104225924}
      - {type: R, active: false, gamma: 1.1184564284117007, alpha: -pi/2}
      - {type: P, active: true, gamma: pi/2, alpha: pi/2, range: [0.30, 0.65]}
    bodies:
      - null
      - {J: [[6.75e-4, 0, 0], [0, tube_J, 0], [0, 0, tube_J]], ms: [0.18, 0, 0], m: 1.2}
      - {J: [[rod_J, 0, 0], [0, rod_J, 0], [0, 0, 6.75e-5]], ms: [0, 0, -0.09], m: 0.6}
  - name: "4"   # U at 135 deg, S at 170 deg; home length 0.500319 m
    joints:
      - {type: R, active: false, gamma: -1.3376349456974925, alpha: pi/2, d: -0.29797363848697533, r: 0.18360749104225924}
      - {type: R, active: false, gamma: 1.118456428411701, alpha: -pi/2}
      - {type: P, active: true, gamma: pi/2, alpha: pi/2, range: [0.30, 0.65]}
    bodies:
      - null
      - {J: [[6.75e-4, 0, 0], [0, tube_J, 0], [0, 0, tube_J]], ms: [0.18, 0, 0], m: 1.2}
      - {J: [[rod_J, 0, 0], [0, rod_J, 0], [0, 0, 6.75e-5]], ms: [0, 0, -0.09], m: 0.6}
  - name: "5"   # U at 225 deg, S at 190 deg; home length 0.500319 m
    joints:
      - {type: R, active: false, gamma: 1.337634945697492, alpha: pi/2, d: -0.2979736384869754, r: -0.1836074910422592}
      - {type: R, active: false, gamma: 1.118456428411701, alpha: -pi/2}
      - {type: P, active: true, gamma: pi/2, alpha: pi/2, range: [0.30, 0.65]}
    bodies:
      - null
      - {J: [[6.75e-4, 0, 0], [0, tube_J, 0], [0, 0, tube_J]], ms: [0.18, 0, 0], m: 1.2}
      - {J: [[rod_J, 0, 0], [0, rod_J, 0], [0, 0, 6.75e-5]], ms: [0, 0, -0.09], m: 0.6}
  - name: "6"   # U at 255 deg, S at 290 deg; home length 0.500319 m
    joints:
      - {type: R, active: false, gamma: 0.7567601566957031, alpha: pi/2, d: -0.29797363848697533, r: 0.18360749104225926}
      - {type: R, active: false, gamma: 1.1184564284117007, alpha: -pi/2}
      - {type: P, active: true, gamma: pi/2, alpha: pi/2, range: [0.30, 0.65]}
    bodies:
      - null
      - {J: [[6.75e-4, 0, 0], [0, tube_J, 0], [0, 0, tube_J]], ms: [0.18, 0, 0], m: 1.2}
      - {J: [[rod_J, 0, 0], [0, rod_J, 0], [0, 0, 6.75e-5]], ms: [0, 0, -0.09], m: 0.6}
platform:
  vertices:   # B_i = 0.2 (cos, sin, 0) of the S azimuths
    - [0.2*cos(-50*pi/180), 0.2*sin(-50*pi/180), 0]
    - [0.2*cos(50*pi/180), 0.2*sin(50*pi/180), 0]
    - [0.2*cos(70*pi/180), 0.2*sin(70*pi/180), 0]
    - [0.2*cos(170*pi/180), 0.2*sin(170*pi/180), 0]
    - [0.2*cos(190*pi/180), 0.2*sin(190*pi/180), 0]
    - [0.2*cos(290*pi/180), 0.2*sin(290*pi/180), 0]
  body:
    J: [[5*(3*0.25^2 + 0.02^2)/12, 0, 0], [0, 5*(3*0.25^2 + 0.02^2)/12, 0], [0, 0, 5*0.25^2/2]]
    ms: [0, 0, 0]
    m: 5
home: [0, 0, 0.45, 0, 0, 0]
