# A trajectory for dynamic identification (interfaces.md section 2): large,
# fast motion of every coordinate at unrelated frequencies, so that the rods'
# accelerations tell the legs' masses from the platform's (tools/run uses it
# with `pkmdyn torques --noise` as synthetic measurements; identify_test has
# the same trajectory).
trajectory:
  duration: 10
  samples: 801
  offset:    [0, 0, 0.26, 0, 0, 0]
  amplitude: [0.06, 0.06, 0.05, pi/5, pi/8, pi/8]
  n:         [23, 29, 19, 17, 31, 37]
  phase:     [0, pi/2, 3*pi/2, 0.3, 1.1, 2.0]
