#!/usr/bin/python3
"""Exit 0 when two fragkit histories hold the same data, bit for bit: every attribute and
every dataset, values compared as bytes (so NaN equals NaN and -0.0 differs from 0.0).
HDF5's own bookkeeping (object timestamps, layout) is not compared.
    same_history.py A.h5 B.h5"""
import sys
import h5py
import numpy as np


def items(f):
    out = {}
    def visit(name, obj):
        for k, v in obj.attrs.items():
            out[f"{name}@{k}"] = np.asarray(v)
        if isinstance(obj, h5py.Dataset):
            out[name] = obj[()]
    for k, v in f.attrs.items():
        out[f"/@{k}"] = np.asarray(v)
    f.visititems(visit)
    return out


a, b = (items(h5py.File(p, "r")) for p in sys.argv[1:3])
bad = sorted(set(a) ^ set(b))
for k in sorted(set(a) & set(b)):
    x, y = np.asarray(a[k]), np.asarray(b[k])
    if x.shape != y.shape or x.dtype != y.dtype or x.tobytes() != y.tobytes():
        bad.append(k)
if bad:
    print("differ:", ", ".join(bad[:20]), file=sys.stderr)
    sys.exit(1)
print(f"same: {len(a)} attributes and datasets")
