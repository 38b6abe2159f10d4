# SPDX-License-Identifier: Apache-2.0
"""The files of a recorded operator session (run-stack's OUT_DIR), as plot-session and the tests
that judge a session read them.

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
