"""Writes the metrics of the "inputs the mesher bench was not tuned on" table of
benches/README.md: a shock along the diagonal, a boundary layer turned 45 degrees, and
the boundary layer along x = 0 instead of y = 0, each interpolated on the 64 x 64 grid
mesh of the unit square (anisotropy 100, as in mmg_inputs.py), for both distances.

    python3 benches/data/turned_metrics.py OUT_DIR
    orphanfree net OUT_DIR/diag_dw.json --count 2000 -o net_diag_dw.json
    orphanfree certify net_diag_dw.json --json
"""

import json
import math
import os
import sys


def sized(hn, ht, nx, ny):
    """The tensor with size hn along the unit normal (nx, ny) and ht across it."""
    a, b = 1 / hn**2, 1 / ht**2
    return [a * nx * nx + b * ny * ny, (a - b) * nx * ny, a * ny * ny + b * nx * nx]


def diag(p):
    """Sizes 0.0005 across the line x = y, growing to 0.05 over about 0.01."""
    f = (p[0] - p[1]) / math.sqrt(2)
    hn = 0.0005 + (0.05 - 0.0005) * (1 - math.exp(-abs(f) / 0.01))
    return sized(hn, 0.05, 1 / math.sqrt(2), -1 / math.sqrt(2))


def layer45(p):
    """Sizes 0.0005 across the line x + y = 0.2, growing to 0.05 at distance 0.2."""
    f = (p[0] + p[1] - 0.2) / math.sqrt(2)
    hn = 0.0005 + (0.05 - 0.0005) * min(abs(f) / 0.2, 1)
    return sized(hn, 0.05, 1 / math.sqrt(2), 1 / math.sqrt(2))


def layerx(p):
    """The mesher bench's boundary layer, at x = 0."""
    hn = 0.0005 + (0.05 - 0.0005) * min(p[0] / 0.2, 1)
    return sized(hn, 0.05, 1, 0)


def main(out):
    n = 64
    vertices = [[i / n, j / n] for j in range(n + 1) for i in range(n + 1)]
    triangles = []
    for j in range(n):
        for i in range(n):
            a = j * (n + 1) + i
            triangles += [[a, a + 1, a + n + 2], [a, a + n + 2, a + n + 1]]
    os.makedirs(out, exist_ok=True)
    for name, f in [("diag", diag), ("layer45", layer45), ("layerx", layerx)]:
        for distance in ["dw", "ls"]:
            metric = {
                "type": "piecewise_linear",
                "vertices": vertices,
                "triangles": triangles,
                "tensors": [f(p) for p in vertices],
            }
            with open(os.path.join(out, f"{name}_{distance}.json"), "w") as file:
                json.dump({"distance": distance, "domain": [[0, 0], [1, 1]], "metric": metric}, file)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else ".")
