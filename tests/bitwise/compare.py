#!/usr/bin/env python3
"""Compares two output trees of tests/bitwise/run_cases.sh bit for bit.

CSV and VTK files must be byte-identical, except the columns/keys that measure wall time.
summary.json files must be equal as JSON after removing timing keys; keys under "case" that the
reference does not have (case keys added since) are ignored, as listed in tests/bitwise/README.md.
Exit 0 when everything matches, 1 otherwise (each difference printed on one line).
"""
import json
import pathlib
import sys

TIMING = {"wall_seconds", "march_wall_seconds", "solver_seconds", "seconds_assembly", "seconds_factorization",
          "seconds_linear_solves", "seconds_jacobian_vector", "seconds_preconditioner_solves"}


def strip(obj, ref=None, path=""):
    if isinstance(obj, dict):
        out = {}
        for k, v in obj.items():
            if k in TIMING:
                continue
            if path.startswith("/case") and ref is not None and k not in ref:
                continue
            out[k] = strip(v, ref.get(k) if isinstance(ref, dict) else None, path + "/" + k)
        return out
    if isinstance(obj, list):
        return [strip(v, ref[i] if isinstance(ref, list) and i < len(ref) else None, path) for i, v in enumerate(obj)]
    return obj


def csv_rows(p):
    lines = p.read_text().splitlines()
    if not lines:
        return lines
    head = lines[0].split(",")
    drop = [i for i, h in enumerate(head) if h in TIMING]
    return [",".join(c for i, c in enumerate(l.split(",")) if i not in drop) for l in lines]


def main(ref, new):
    ref, new = pathlib.Path(ref), pathlib.Path(new)
    bad = 0
    files = sorted(p.relative_to(ref) for p in ref.rglob("*") if p.is_file() and p.suffix != ".log")
    if not files:
        print(f"{ref}: no reference files")
        return 1
    for rel in files:
        a, b = ref / rel, new / rel
        if not b.exists():
            print(f"missing: {rel}")
            bad += 1
            continue
        if rel.suffix == ".json":
            ja = json.loads(a.read_text())
            jb = json.loads(b.read_text())
            if strip(ja) != strip(jb, ja):
                sa, sb = strip(ja), strip(jb, ja)
                keys = sorted(set(sa) | set(sb))
                diff = [k for k in keys if sa.get(k) != sb.get(k)]
                print(f"differs: {rel} (keys {diff})")
                bad += 1
        elif rel.suffix == ".csv":
            if csv_rows(a) != csv_rows(b):
                ra, rb = csv_rows(a), csv_rows(b)
                first = next((i for i, (x, y) in enumerate(zip(ra, rb)) if x != y), min(len(ra), len(rb)))
                print(f"differs: {rel} (first at line {first + 1})")
                bad += 1
        elif a.read_bytes() != b.read_bytes():
            print(f"differs: {rel}")
            bad += 1
    for p in sorted(new.rglob("*")):
        rel = p.relative_to(new)
        if p.is_file() and p.suffix != ".log" and not p.name.startswith(".") and not (ref / rel).exists():
            print(f"new file (not in the reference): {rel}")
    print(f"bitwise: {len(files) - bad} passed, {bad} failed")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2]))
