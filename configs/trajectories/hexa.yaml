# A trajectory of the interfaces.md section 2 family for configs/hexa.yaml, about
# its home pose (0, 0, 0.27): 2 cm and 6 deg amplitudes, every harmonic a whole
# number of half periods over 10 s; the cranks stay inside [-pi/2, pi/2]
# (tests/reference_mujoco_test.cpp, "[hexa]", prints their extremes).
trajectory:
  duration: 10
  samples: 201
  offset:    [0, 0, 0.27, 0, 0, 0]
  amplitude: [0.02, 0.02, 0.02, 6*pi/180, 6*pi/180, 6*pi/180]
  n:         [4, 6, 2, 4, 6, 2]
  phase:     [0, 0, 0, pi/2, 0, pi/4]
