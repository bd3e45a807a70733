#!/usr/bin/env python3
"""Compare one figure of two summary.json files:
compare_summaries.py A KEY OP B [MARGIN] asserts A[KEY] OP B[KEY] + MARGIN,
with OP one of < <= > >=. Prints the figures compared."""
import json
import operator
import sys

ops = {"<": operator.lt, "<=": operator.le, ">": operator.gt,
       ">=": operator.ge}
a, key, op, b = sys.argv[1:5]
margin = float(sys.argv[5]) if len(sys.argv) > 5 else 0.
x, y = json.load(open(a)).get(key), json.load(open(b)).get(key)
good = x is not None and y is not None and ops[op](x, y + margin)
print(f"{'ok  ' if good else 'FAIL'} {key}: {x} {op} {y} + {margin}")
sys.exit(0 if good else 1)
