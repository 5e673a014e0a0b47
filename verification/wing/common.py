"""Shared by the wing verification scripts: their command line and the modal identification."""
import json
import os
import subprocess


def parse_args(argv, value_flags=(), switches=()):
    """AEROMOL PROJECT_DIR OUT_DIR plus `--flag VALUE` and `--switch` options, in any order.
    Returns (aeromol, project, out, {flag: value}, {switch: bool}); OUT_DIR is created."""
    args = list(argv)
    opts = {}
    for flag in value_flags:
        if flag in args:
            i = args.index(flag)
            opts[flag] = args[i + 1]
            del args[i:i + 2]
    on = {s: s in args for s in switches}
    args = [a for a in args if a not in switches]
    aeromol, project, out = args[:3]
    os.makedirs(out, exist_ok=True)
    return aeromol, project, out, opts, on


def identify(aeromol, history, signal="q1", start=5):
    """`aeromol identify` of one history column from tau = start (eq. 9), as JSON."""
    out = subprocess.run([aeromol, "identify", history, "--signal", signal, "--from", str(start)], check=True,
                         capture_output=True, text=True).stdout
    return json.loads(out)
