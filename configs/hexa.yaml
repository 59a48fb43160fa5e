# A rotary hexapod (6-RUS, "Hexa") of pkmdyn's own design, general-legs.md
# section 2 (R-U leg type). Format: interfaces.md section 1 and general-legs.md
# section 1. Units: m, rad, kg, kg m^2.
#
# Geometry. Six motors on the base plane z = 0 at radius rb = 0.2 m, in pairs at
# azimuths -15, 15, 105, 135, 225, 255 deg; each turns a crank of length lc =
# 0.08 m in the vertical plane through the base centre and its own motor axis,
# which is horizontal and tangential. At the crank's end a U joint carries a
# rod of length lr = 0.30 m to a spherical joint on the platform, at radius rp =
# 0.10 m and azimuths -50, 50, 70, 170, 190, 290 deg (the legs joined in the
# zig-zag of configs/gough-stewart.yaml). Home p = (0, 0, 0.27), B_R_P = I: the
# three-fold and mirror symmetry gives every crank the same angle there; the
# height is chosen so that each crank is about 0.55 rad above horizontal and
# about perpendicular to its rod (the height with the crank at q_1 is
# lc sin q_1 + sqrt(lr^2 - |B_i - C_i|^2), C_i's horizontal distance to B_i
# 0.195 m there), away from the folded and stretched leg singularities.
#
# KK parameters of leg i (frame 0 = B), from its motor azimuth a_i:
#   joint 1, R (crank, active): gamma = a_i, alpha = pi/2, d = rb: the origin on
#     the base circle, z_1 = (sin a_i, -cos a_i, 0) tangential, x_1 radial at
#     q_1 = 0 and vertical (upward) at q_1 = pi/2; range [-pi/2, pi/2];
#   joint 2, R (U, first axis): d = lc: parallel to the motor axis at the
#     crank's end C_i, off the first axis by lc;
#   joint 3, R (U, second axis): alpha = pi/2, d = 0: meets the first at C_i;
#     at q_2 = q_3 = 0 the rod (x_3) points along x_2, perpendicular to both U
#     axes, as the universal-joint rule needs;
#   tip: [lr, 0, 0] in frame 3, the spherical joint's centre at the rod's end.
#   elbow 1 (general-legs.md, R-U): z_1 . ((C_i - O_1) x (v_i - C_i)) > 0, the
#     rod rising from the crank's end (at q_1 = 0 the sign is that of the rod's
#     vertical component).
#
# Bodies, each about its KK frame origin in that frame (parallel-axis theorem
# J = J_c + m (|c|^2 1 - c c^T), ms = m c, c the centre of mass):
#   crank (frame 1): uniform bar 0.3 kg, lc long along x_1, square section
#     0.02 m: c = (0.04, 0, 0), J_c = diag(m 2 a^2 / 12, m (lc^2 + a^2) / 12, same)
#     = diag(2e-5, 1.7e-4, 1.7e-4); J = diag(2e-5, 6.5e-4, 6.5e-4).
#   U cross: massless (null).
#   rod (frame 3): uniform solid rod 0.15 kg, lr long along x_3, radius 0.008:
#     c = (0.15, 0, 0), J_c = diag(m r^2 / 2, m (3 r^2 + lr^2) / 12, same)
#     = diag(4.8e-6, 1.1274e-3, 1.1274e-3); J = diag(4.8e-6, 4.5024e-3, 4.5024e-3).
#   platform: uniform disc 2 kg, radius 0.12, thickness 0.015, centre of mass at
#     P's origin: J = diag(m (3 R^2 + h^2) / 12, same, m R^2 / 2).
name: hexa
gravity: [0, 0, -9.81]
constants:
  rb: 0.2
  lc: 0.08
  lr: 0.3
  rp: 0.1
legs:
  - name: "1"   # motor at -15 deg, spherical joint at -50 deg
    elbow: 1
    joints:
      - {type: R, active: true, gamma: -15*pi/180, alpha: pi/2, d: rb, range: [-pi/2, pi/2]}
      - {type: R, active: false, d: lc}
      - {type: R, active: false, alpha: pi/2}
    tip: [lr, 0, 0]
    bodies:
      - {J: [[2e-5, 0, 0], [0, 6.5e-4, 0], [0, 0, 6.5e-4]], ms: [0.012, 0, 0], m: 0.3}
      - null
      - {J: [[4.8e-6, 0, 0], [0, 4.5024e-3, 0], [0, 0, 4.5024e-3]], ms: [0.0225, 0, 0], m: 0.15}
  - name: "2"   # motor at 15 deg, spherical joint at 50 deg
    elbow: 1
    joints:
      - {type: R, active: true, gamma: 15*pi/180, alpha: pi/2, d: rb, range: [-pi/2, pi/2]}
      - {type: R, active: false, d: lc}
      - {type: R, active: false, alpha: pi/2}
    tip: [lr, 0, 0]
    bodies:
      - {J: [[2e-5, 0, 0], [0, 6.5e-4, 0], [0, 0, 6.5e-4]], ms: [0.012, 0, 0], m: 0.3}
      - null
      - {J: [[4.8e-6, 0, 0], [0, 4.5024e-3, 0], [0, 0, 4.5024e-3]], ms: [0.0225, 0, 0], m: 0.15}
  - name: "3"   # motor at 105 deg, spherical joint at 70 deg
    elbow: 1
    joints:
      - {type: R, active: true, gamma: 105*pi/180, alpha: pi/2, d: rb, range: [-pi/2, pi/2]}
      - {type: R, active: false, d: lc}
      - {type: R, active: false, alpha: pi/2}
    tip: [lr, 0, 0]
    bodies:
      - {J: [[2e-5, 0, 0], [0, 6.5e-4, 0], [0, 0, 6.5e-4]], ms: [0.012, 0, 0], m: 0.3}
      - null
      - {J: [[4.8e-6, 0, 0], [0, 4.5024e-3, 0], [0, 0, 4.5024e-3]], ms: [0.0225, 0, 0], m: 0.15}
  - name: "4"   # motor at 135 deg, spherical joint at 170 deg
    elbow: 1
    joints:
      - {type: R, active: true, gamma: 135*pi/180, alpha: pi/2, d: rb, range: [-pi/2, pi/2]}
      - {type: R, active: false, d: lc}
      - {type: R, active: false, alpha: pi/2}
    tip: [lr, 0, 0]
    bodies:
      - {J: [[2e-5, 0, 0], [0, 6.5e-4, 0], [0, 0, 6.5e-4]], ms: [0.012, 0, 0], m: 0.3}
      - null
      - {J: [[4.8e-6, 0, 0], [0, 4.5024e-3, 0], [0, 0, 4.5024e-3]], ms: [0.0225, 0, 0], m: 0.15}
  - name: "5"   # motor at 225 deg, spherical joint at 190 deg
    elbow: 1
    joints:
      - {type: R, active: true, gamma: 225*pi/180, alpha: pi/2, d: rb, range: [-pi/2, pi/2]}
      - {type: R, active: false, d: lc}
      - {type: R, active: false, alpha: pi/2}
    tip: [lr, 0, 0]
    bodies:
      - {J: [[2e-5, 0, 0], [0, 6.5e-4, 0], [0, 0, 6.5e-4]], ms: [0.012, 0, 0], m: 0.3}
      - null
      - {J: [[4.8e-6, 0, 0], [0, 4.5024e-3, 0], [0, 0, 4.5024e-3]], ms: [0.0225, 0, 0], m: 0.15}
  - name: "6"   # motor at 255 deg, spherical joint at 290 deg
    elbow: 1
    joints:
      - {type: R, active: true, gamma: 255*pi/180, alpha: pi/2, d: rb, range: [-pi/2, pi/2]}
      - {type: R, active: false, d: lc}
      - {type: R, active: false, alpha: pi/2}
    tip: [lr, 0, 0]
    bodies:
      - {J: [[2e-5, 0, 0], [0, 6.5e-4, 0], [0, 0, 6.5e-4]], ms: [0.012, 0, 0], m: 0.3}
      - null
      - {J: [[4.8e-6, 0, 0], [0, 4.5024e-3, 0], [0, 0, 4.5024e-3]], ms: [0.0225, 0, 0], m: 0.15}
platform:
  vertices:   # rp (cos, sin, 0) of the spherical joints' azimuths
    - [rp*cos(-50*pi/180), rp*sin(-50*pi/180), 0]
    - [rp*cos(50*pi/180), rp*sin(50*pi/180), 0]
    - [rp*cos(70*pi/180), rp*sin(70*pi/180), 0]
    - [rp*cos(170*pi/180), rp*sin(170*pi/180), 0]
    - [rp*cos(190*pi/180), rp*sin(190*pi/180), 0]
    - [rp*cos(290*pi/180), rp*sin(290*pi/180), 0]
  body:
    J: [[2*(3*0.12^2 + 0.015^2)/12, 0, 0], [0, 2*(3*0.12^2 + 0.015^2)/12, 0], [0, 0, 2*0.12^2/2]]
    ms: [0, 0, 0]
    m: 2
home: [0, 0, 0.27, 0, 0, 0]
