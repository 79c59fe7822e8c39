#!/usr/bin/env python3
"""compare_points.py A B TOL_U TOL_R [TOL_DAMAGE]: two points.csv files of the same points.
Passes when max |Δu| / max |u| ≤ TOL_U and max |Δr| / max |r| ≤ TOL_R (and, with TOL_DAMAGE,
max |Δφ| ≤ TOL_DAMAGE); prints the measured differences either way."""
import csv
import sys

a = list(csv.DictReader(open(sys.argv[1])))
b = list(csv.DictReader(open(sys.argv[2])))
tol = {"u": float(sys.argv[3]), "r": float(sys.argv[4])}
if len(a) != len(b) or any(x[c] != y[c] for x, y in zip(a, b) for c in ("x", "y", "z")):
    print("FAIL: the points differ")
    sys.exit(1)
worst = {}
for name, grp in (("u", ("ux", "uy", "uz")), ("r", ("rx", "ry", "rz"))):
    m = max(abs(float(x[c])) for x in a for c in grp)
    d = max(abs(float(x[c]) - float(y[c])) for x, y in zip(a, b) for c in grp)
    worst[name] = d / m if m > 0 else d
ok = all(worst[k] <= tol[k] for k in tol)
msg = (f"max relative difference u {worst['u']:.3e}, r {worst['r']:.3e} "
       f"(tolerances {tol['u']:g}, {tol['r']:g})")
if len(sys.argv) > 5:
    dmg = max(abs(float(x["damage"]) - float(y["damage"])) for x, y in zip(a, b))
    ok = ok and dmg <= float(sys.argv[5])
    msg += f", damage {dmg:.3e} (tolerance {float(sys.argv[5]):g})"
print(("ok   " if ok else "FAIL: ") + msg)
sys.exit(0 if ok else 1)
