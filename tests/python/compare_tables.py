#!/usr/bin/env python3
"""Compares two ridestudy tables point by point: same rows, same columns, every value equal
(floats bit for bit, NaN equal to NaN). Exit 0 when identical.

usage: compare_tables.py RESULTS_DIR_A RESULTS_DIR_B
"""
import sys

import polars as pl


def main() -> int:
    a, b = (pl.read_parquet(f"{d}/*.parquet").sort("point") for d in sys.argv[1:3])
    if a.shape != b.shape or a.columns != b.columns:
        print(f"shapes or columns differ: {a.shape} {b.shape}")
        return 1
    if a["point"].n_unique() != a.height:
        print("duplicated points")
        return 1
    if not a.equals(b, null_equal=True):
        for col in a.columns:
            x, y = a[col], b[col]
            same = (x == y) | (x.is_nan() & y.is_nan()) if x.dtype.is_float() else (x == y)
            if not same.fill_null(True).all():
                print(f"column {col} differs")
        return 1
    print(f"identical: {a.height} rows x {a.width} columns")
    return 0


if __name__ == "__main__":
    sys.exit(main())
