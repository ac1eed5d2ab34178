#!/usr/bin/python3
"""Forward-error table on the CAREX closed-form cases: schur, newton-kleinman, SLICOT SB02MD (from
`sdre bench carex --json`) and SciPy's solve_continuous_are (here), as a Markdown table.

Usage (repository root):  /usr/bin/python3 solvers/carex_table.py [path/to/sdre]
Debian's numpy/scipy import only under /usr/bin/python3.
"""
import json
import subprocess
import sys

import numpy as np
import scipy
from scipy.linalg import solve_continuous_are

sdre = sys.argv[1] if len(sys.argv) > 1 else "build/bin/sdre"
data = json.loads(subprocess.run([sdre, "bench", "carex", "--json"], check=True,
                                 capture_output=True, text=True).stdout)
print(f"| case | n | kappa | schur | newton-kleinman | SLICOT SB02MD | SciPy {scipy.__version__} |")
print("|---|---|---|---|---|---|---|")
for c in data["cases"]:
    A, B, Q, R, X = (np.array(c[k], dtype=float) for k in ("A", "B", "Q", "R", "X"))
    try:
        xs = solve_continuous_are(A, B, Q, R)
        scipy_error = np.linalg.norm(xs - X) / np.linalg.norm(X)
    except Exception:  # noqa: BLE001 - a failure is a table entry
        scipy_error = float("nan")
    e = c["errors"]
    kappa = f"{c['kappa']:.1e}" if c["kappa"] > 0 else "-"
    cells = [e["schur"], e["newton-kleinman"], e["slicot-sb02md"], scipy_error]
    print(f"| {c['case']} | {c['n']} | {kappa} | " + " | ".join(f"{v:.1e}" for v in cells) + " |")
print(f"\n(git {data['git']}; forward error ||X - X_exact||_F / ||X_exact||_F)")
