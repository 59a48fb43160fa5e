# A trajectory of the interfaces.md section 2 family for configs/gough-stewart.yaml,
# about its home pose (0, 0, 0.45): 4-5 cm and 10 deg amplitudes, every harmonic
# a whole number of half periods over 10 s. Along it the leg lengths stay in
# [0.41, 0.60] m, inside the range [0.30, 0.65] (the q<leg>_3 columns of
# `pkmdyn torques --config configs/gough-stewart.yaml --trajectory
# configs/trajectories/gough-stewart.yaml`), and cond(J_M^-1) stays below 3.9
# (`pkmdyn kinematics` with the same flags).
trajectory:
  duration: 10
  samples: 201
  offset:    [0, 0, 0.45, 0, 0, 0]
  amplitude: [0.05, 0.04, 0.04, 10*pi/180, 10*pi/180, 10*pi/180]
  n:         [4, 6, 2, 4, 6, 2]
  phase:     [0, 0, 0, pi/2, 0, pi/4]
