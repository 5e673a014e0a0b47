#!/usr/bin/env python3
"""Speed benchmark of issue 12 (a program, not a test): wall time of the real cases, each measured
as a ratio against a reference binary (today's default before a change) in the same run, and the
cost per cell as the mesh grows, in 2-D and on the 159x49 mesh extruded to 16 spanwise planes.

usage: speed.py NEW_AEROMOL [--base OLD_AEROMOL] [--out DIR] [--repeat N] [--skip-scaling]
       [--largest 641]

Every figure is the fastest of --repeat runs (the machine's noise is +-40 %). Thread counts are
set with OMP_NUM_THREADS. Prints markdown tables and writes DIR/speed.json.
"""
import argparse
import json
import os
import platform
import shutil
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
STEADY = os.path.join(ROOT, "models", "naca0012_steady.toml")
ISOGAI = os.path.join(ROOT, "models", "isogai_case_a.toml")


def run(binary, case, sets, out, threads):
    shutil.rmtree(out, ignore_errors=True)
    cmd = [binary, "run", case, "--out", out, "-q"]
    for s in sets:
        cmd += ["--set", s]
    env = dict(os.environ, OMP_NUM_THREADS=str(threads))
    t0 = time.monotonic()
    p = subprocess.run(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    wall = time.monotonic() - t0
    summary = {}
    path = os.path.join(out, "summary.json")
    if os.path.exists(path):
        with open(path) as f:
            summary = json.load(f)
    return {"code": p.returncode, "wall": wall, "summary": summary, "stderr": p.stderr.strip()[-300:]}


def best(binary, case, sets, out, threads, repeat, key):
    runs = [run(binary, case, sets, out, threads) for _ in range(repeat)]
    good = [r for r in runs if r["code"] == 0]
    if not good:
        return {"failed": runs[-1]["stderr"] or f"exit {runs[-1]['code']}"}
    return min(good, key=key)


def steady_figures(r):
    s = r["summary"]
    st = s.get("statistics", {})
    return {
        "seconds": s.get("wall_seconds", r["wall"]),
        "iterations": s.get("iterations", len(s.get("history", [])) or None),
        "linear_iterations": st.get("linear_iterations"),
        "drop": s.get("residual_drop_orders"),
    }


def march_figures(r):
    s = r["summary"]
    st = s.get("statistics", {})
    steps = max(1, s.get("steps", 1))
    return {
        "seconds_per_step": s.get("march_wall_seconds", 0.0) / steps,
        "steps": steps,
        "newton_per_step": (st.get("nonlinear_iterations") or 0) / steps,
        "gmres_per_step": (st.get("linear_iterations") or 0) / steps,
        "steady_iterations": (s.get("steady") or {}).get("iterations"),
    }


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("new")
    ap.add_argument("--base")
    ap.add_argument("--out", default="/tmp/aeromol_speed")
    ap.add_argument("--repeat", type=int, default=2)
    ap.add_argument("--skip-scaling", action="store_true")
    ap.add_argument("--largest", type=int, default=641)
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    result = {"machine": f"{platform.node()} {platform.processor()} {os.cpu_count()} cores",
              "date": time.strftime("%Y-%m-%d %H:%M"), "steady": {}, "march": {}, "scaling": []}
    variants = ([("base", a.base, 1)] if a.base else []) + [("new, 1 thread", a.new, 1), ("new, 2 threads", a.new, 2)]

    # 1. Steady NACA 0012 M 0.8, 159x49, 10-order drop.
    print("## Steady NACA 0012, M 0.8, 159x49, 10 orders\n")
    print("| binary | s | Newton | GMRES | ratio to base |\n|---|---|---|---|---|")
    ref = None
    for name, binary, threads in variants:
        r = best(binary, STEADY, [], os.path.join(a.out, "steady"), threads, a.repeat + 1,
                 key=lambda r: r["summary"].get("wall_seconds", r["wall"]))
        f = steady_figures(r) if "failed" not in r else {"failed": r["failed"]}
        result["steady"][name] = f
        if "failed" in f:
            print(f"| {name} | failed: {f['failed']} | | | |")
            continue
        ref = ref or f["seconds"]
        print(f"| {name} | {f['seconds']:.2f} | {f['iterations']} | {f['linear_iterations']} | "
              f"{ref / f['seconds']:.2f}x |")
    sys.stdout.flush()

    # 2. Isogai Case A transients on 159x49 (20 steps from the paper's start, Qbar 0.5).
    print("\n## Isogai Case A, 159x49, Qbar 0.5, 20 steps: s per step (Newton, GMRES per step)\n")
    schemes = [("stm", 0.1, []), ("monolithic-imex", 0.1, []), ("monolithic-imex", 0.2, []),
               ("monolithic-implicit", 0.1, []), ("monolithic-bdf", 0.1, ["coupling.scheme=monolithic-implicit",
                                                                          "time.integrator=cvode-bdf"])]
    print("| scheme | dt | " + " | ".join(n for n, _, _ in variants) + " | speed-up 1 / 2 threads |")
    print("|---|---|" + "---|" * len(variants) + "---|")
    for scheme, dt, extra in schemes:
        sets = [f"aeroelastic.dt={dt}", f"aeroelastic.duration={20 * dt:g}"]
        sets += extra if extra else [f"coupling.scheme={scheme}"]
        cells, per = [], {}
        for name, binary, threads in variants:
            r = best(binary, ISOGAI, sets, os.path.join(a.out, "march"), threads, a.repeat,
                     key=lambda r: r["summary"].get("march_wall_seconds", 1e9))
            f = march_figures(r) if "failed" not in r else {"failed": r["failed"]}
            per[name] = f
            cells.append("failed" if "failed" in f else
                         f"{f['seconds_per_step']:.3f} ({f['newton_per_step']:.1f}, {f['gmres_per_step']:.0f})")
        result["march"][f"{scheme} dt {dt}"] = per
        sp = ""
        if a.base and all("failed" not in per[n] for n, _, _ in variants):
            b = per["base"]["seconds_per_step"]
            sp = f"{b / per['new, 1 thread']['seconds_per_step']:.2f}x / {b / per['new, 2 threads']['seconds_per_step']:.2f}x"
        print(f"| {scheme} | {dt} | " + " | ".join(cells) + f" | {sp} |")
        sys.stdout.flush()

    # 3. Mesh scaling (new binary, one thread): steady to 10 orders and STM steps at dt 0.1.
    if not a.skip_scaling:
        print("\n## Cost per cell as the mesh grows (new binary, 1 thread)\n")
        print("| mesh | cells | steady s | Newton | GMRES | steady us/cell | STM s/step | GMRES/step | "
              "STM us/cell/step |\n|---|---|---|---|---|---|---|---|---|")
        meshes = [(81, 25, 1), (161, 49, 1), (321, 97, 1), (641, 193, 1), (159, 49, 16)]
        for ni, nj, nk in meshes:
            if ni > a.largest:
                continue
            m = [f"mesh.ni={ni}", f"mesh.nj={nj}"] + ([f"mesh.span_planes={nk}"] if nk > 1 else [])
            cells = (ni - 1) * (nj - 1) * max(1, nk - 1)
            rs = best(a.new, STEADY, m, os.path.join(a.out, "scale_steady"), 1, 1,
                      key=lambda r: r["summary"].get("wall_seconds", 1e9))
            steps = 10 if ni * nj * nk < 200000 else 5
            ru = best(a.new, ISOGAI, m + [f"aeroelastic.duration={0.1 * steps:g}"],
                      os.path.join(a.out, "scale_march"), 1, 1, key=lambda r: r["summary"].get("march_wall_seconds", 1e9))
            fs = steady_figures(rs) if "failed" not in rs else None
            fu = march_figures(ru) if "failed" not in ru else None
            row = {"mesh": f"{ni}x{nj}" + (f"x{nk}" if nk > 1 else ""), "cells": cells, "steady": fs, "stm": fu,
                   "steady_failure": rs.get("failed"), "stm_failure": ru.get("failed")}
            result["scaling"].append(row)
            s_txt = (f"{fs['seconds']:.2f} | {fs['iterations']} | {fs['linear_iterations']} | "
                     f"{1e6 * fs['seconds'] / cells:.1f}") if fs else "failed | | |"
            u_txt = (f"{fu['seconds_per_step']:.3f} | {fu['gmres_per_step']:.0f} | "
                     f"{1e6 * fu['seconds_per_step'] / cells:.2f}") if fu else "failed | |"
            print(f"| {row['mesh']} | {cells} | {s_txt} | {u_txt} |")
            sys.stdout.flush()
    with open(os.path.join(a.out, "speed.json"), "w") as f:
        json.dump(result, f, indent=1)


if __name__ == "__main__":
    main()
