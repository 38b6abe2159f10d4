# SPDX-License-Identifier: Apache-2.0
"""The files of a recorded operator session (run-stack's OUT_DIR), and a plain capture of the
daemon's telemetry (`sdh-teleop record` CSV or `sdh-teleop watch` JSON lines), as plot-session
and the tests that judge a session read them.

Debian's python3 and its standard library only: the tests import it in the user-mode Linux guest.
"""

import csv
import json
import os
import tomllib

SOURCE_DIR = os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", "..")
SHIPPED_CONFIG = os.path.join(SOURCE_DIR, "config", "sdh-teleopd.toml")
TEXT_COLUMNS = ("phase", "command", "outcome", "refusal")
# What a session must show, and which refusals are limits: defined once for every judge, in C++,
# Python and shell alike (see the file).
with open(os.path.join(SOURCE_DIR, "tests", "acceptance.toml"), "rb") as _f:
    ACCEPTANCE = tomllib.load(_f)
LIMIT_REFUSALS = tuple(ACCEPTANCE["limit_refusals"])


def daemon_params(directory):
    """The daemon's [params] as it ran: DIR/sdh-teleopd.toml over the shipped defaults."""
    merged = {}
    for path in (SHIPPED_CONFIG, os.path.join(directory, "sdh-teleopd.toml")):
        with open(path, "rb") as f:
            merged.update(tomllib.load(f).get("params", {}))
    return merged


def read_steps(path):
    """steps.csv, a row per press with its numbers as floats; ValueError unless it runs from the
    close to the open."""
    with open(path, newline="", encoding="ascii") as f:
        rows = list(csv.DictReader(f))
    if not rows or rows[0]["command"] != "close" or rows[-1]["command"] != "open":
        raise ValueError(f"{path}: not a session from close to open")
    for r in rows:
        for k, v in r.items():
            if k not in TEXT_COLUMNS:
                r[k] = float(v)
    return rows


def read_json_lines(path):
    """telemetry.jsonl or truth.jsonl: a record per line."""
    with open(path, encoding="utf-8") as f:
        return [json.loads(line) for line in f if line.strip()]


# The record CSV's columns that hold arrays of the watch record, element by element.
RECORD_ARRAYS = {
    "pad_force_n": ("pad_force_n_1", "pad_force_n_2"),
    "joints_deg": ("joint_axis1_deg", "joint_axis2_deg", "joint_axis5_deg", "joint_axis6_deg"),
    "targets_deg": ("target_axis1_deg", "target_axis2_deg", "target_axis5_deg", "target_axis6_deg"),
    "force_band_n": ("force_band_min_n", "force_band_max_n"),
    "contact_along_mm": ("contact_along_mm_1", "contact_along_mm_2"),
}
RECORD_TEXT = ("wall_time_utc", "state", "command", "event", "refusal", "faults", "joint_link", "tactile_link", "slip")
RECORD_FLAGS = ("grasped", "s_f", "s_g", "s_g_turn", "orientation_trusted")


def read_record_csv(path):
    """An `sdh-teleop record` CSV as watch records: arrays put back together, flags as booleans,
    numbers as floats; an empty cell (a field the daemon did not send) is None. ValueError when
    the header is not a record's."""
    with open(path, newline="", encoding="utf-8") as f:
        reader = csv.DictReader(f)
        if not reader.fieldnames or "time_s" not in reader.fieldnames:
            raise ValueError(f"{path}: not an sdh-teleop record CSV (no time_s column)")
        rows = list(reader)
    records = []
    for row in rows:
        r = {}
        for key, cell in row.items():
            if key in RECORD_TEXT:
                r[key] = cell if cell != "" else None
            elif key in RECORD_FLAGS:
                r[key] = None if cell == "" else cell == "1"
            else:
                r[key] = float(cell) if cell != "" else None
        for name, columns in RECORD_ARRAYS.items():
            values = [r.pop(c, None) for c in columns]
            r[name] = None if all(v is None for v in values) else values
        records.append(r)
    return records


def read_capture(path):
    """A plain capture: a record CSV, or watch JSON lines (the first non-blank character a brace)."""
    with open(path, encoding="utf-8") as f:
        head = f.read(1024).lstrip()
    return read_json_lines(path) if head.startswith("{") else read_record_csv(path)
