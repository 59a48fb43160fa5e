# Trajectory A of the paper (mepam-model.md section 8), in the format of
# interfaces.md section 2.
trajectory:
  duration: 10
  samples: 201
  offset:    [0, 0, 0.26, 0, 0, 0]
  amplitude: [0.05, 0.04, 0.07, pi/4, pi/6, pi/5]
  n:         [6, 4, 4, 4, 2, 6]
  phase:     [0, 0, 3*pi/2, 0, 0, 0]
