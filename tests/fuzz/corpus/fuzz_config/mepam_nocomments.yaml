name: mepam
gravity: [0, 0, -9.81]

constants:
  wz: 0.11
  wx: 0
  r1: 0.167
  d1: 0.137
  d2: 0.1375
  d3: 0.052
  psi: pi/6

limits:
  leg_condition: 1e-6
  parallel_condition: 1e6

legs:
  - name: "1"
    elbow: 1
    motors: [[1, 0], [1, 1]]
    joints:
      - {type: R, active: true, gamma: pi/2, b: wz, alpha: pi/2, d: wx, r: r1}
      - {type: R, active: true, d: d1}
      - {type: P, active: false, alpha: pi, d: d2, range: [0.0, 0.25]}
    bodies:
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
    bodies:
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
    bodies:
      - {J: [[2.851e-6, 0, -0.7160e-6], [0, 196.5e-6, 0], [-0.7160e-6, 0, 199.0e-6]],
         ms: [0.0021, 0, -5.913e-6], m: 0.0415}
      - {J: [[25.28e-6, 2.961e-6, 15.32e-6], [2.961e-6, 266.6e-6, -0.0150e-6], [15.32e-6, -0.0150e-6, 243.6e-6]],
         ms: [0.0023, 3.906e-5, -4.576e-4], m: 0.0544}
      - {J: [[524.9e-6, 0, 0], [0, 524.9e-6, 0], [0, 0, 0.1970e-6]],
         ms: [0, 0, -3.94e-3], m: 0.0394}

platform:
  vertices:
    - [d3, 0, 0]
    - [-d3*sin(psi), d3*cos(psi), 0]
    - [-d3*sin(psi), -d3*cos(psi), 0]
  body:
    J: [[34.16e-6, -0.0500e-6, -0.0070e-6], [-0.0500e-6, 34.10e-6, 0.0160e-6], [-0.0070e-6, 0.0160e-6, 63.13e-6]]
    ms: [3.723e-6, -6.101e-6, 33.97e-6]
    m: 0.0809

home: [0, 0, 0.26, 0, 0, 0]
