"""Per-sample cost of MEPaM's compiled pipeline_ki_base over 100,000 states:
from Python (the whole call: argument checks, output arrays, the C++ loop)
against the C++ loop of calls alone (timed inside the same call).

    PYTHONPATH=build/python /usr/bin/python3 python/time_pipeline.py
"""
import time

import numpy as np

import pkmdyn

N, REPEATS = 100_000, 7
rng = np.random.default_rng(1)
phi = rng.uniform(-0.3, 0.3, (N, 3))
c, s = np.cos(phi), np.sin(phi)
R = np.stack([c[:, 0] * c[:, 1], c[:, 0] * s[:, 1] * s[:, 2] - s[:, 0] * c[:, 2], c[:, 0] * s[:, 1] * c[:, 2] + s[:, 0] * s[:, 2],
              s[:, 0] * c[:, 1], s[:, 0] * s[:, 1] * s[:, 2] + c[:, 0] * c[:, 2], s[:, 0] * s[:, 1] * c[:, 2] - c[:, 0] * s[:, 2],
              -s[:, 1], c[:, 1] * s[:, 2], c[:, 1] * c[:, 2]], axis=1)
args = dict(R=R, p=np.column_stack([rng.uniform(-0.03, 0.03, (N, 2)), rng.uniform(0.22, 0.3, N)]),
            v=rng.normal(0, 0.1, (N, 3)), omega=rng.normal(0, 0.5, (N, 3)), vdot=rng.normal(0, 1, (N, 3)),
            omegadot=rng.normal(0, 5, (N, 3)), wrench=np.zeros((N, 6)))
python_s, cpp_s = [], []
for _ in range(REPEATS):
    t0 = time.perf_counter()
    r = pkmdyn.compiled.pipeline_ki_base(**args)
    python_s.append(time.perf_counter() - t0)
    cpp_s.append(r["cpp_seconds"])
assert (r["status"] == 0).all()
py_ns, cpp_ns = 1e9 * min(python_s) / N, 1e9 * min(cpp_s) / N
print(f"pipeline_ki_base over {N} states, best of {REPEATS}:")
print(f"  from Python  {py_ns:8.1f} ns/sample")
print(f"  C++ loop     {cpp_ns:8.1f} ns/sample")
print(f"  ratio        {py_ns / cpp_ns:8.3f}")
