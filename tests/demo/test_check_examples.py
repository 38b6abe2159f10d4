#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""check-examples on made-up recordings: a session that meets every assertion passes, and each
assertion, broken alone, fails it with its own message. The vcan examples only ever show it
passing; this is what shows each of its checks can fail.

  python3 test_check_examples.py   (Debian's python3, standard library only)
"""

import csv
import json
import os
import subprocess
import tempfile
import unittest

HERE = os.path.dirname(os.path.realpath(__file__))
CHECK = os.path.join(HERE, "check-examples")

LIMIT_REFUSALS = 3
STEP_DEG = 1.0
COLUMNS = ["press", "phase", "command", "outcome", "refusal", "truth_time_s", "orientation_deg", "truth_deg",
           "grasp_force_n", "force_band_min_n", "force_band_max_n", "squeeze_mm"]


def good_session():
    """Close, three steps to +3° and three friction refusals there, six steps to −3° and three
    refusals there, two back, four alternating, open; the estimate 0.1° off the truth, the force
    6.2 N inside the band the core reported, (5.5, 8.0) N."""
    presses = [("close", "close", "grasped", "none", 0.0)]
    presses += [("ccw_to_limit", "ccw", "turned", "none", float(d)) for d in (1, 2, 3)]
    presses += [("ccw_to_limit", "ccw", "refused", "friction", 3.0)] * LIMIT_REFUSALS
    presses += [("cw_to_limit", "cw", "turned", "none", float(d)) for d in (2, 1, 0, -1, -2, -3)]
    presses += [("cw_to_limit", "cw", "refused", "unreachable", -3.0)] * LIMIT_REFUSALS
    presses += [("leave_limit", "ccw", "turned", "none", float(d)) for d in (-2, -1)]
    presses += [("alternating", c, "turned", "none", d) for c, d in (("ccw", 0.0), ("cw", -1.0), ("ccw", 0.0),
                                                                     ("cw", -1.0))]
    presses += [("open", "open", "opened", "none", -1.0)]
    return [{"press": i, "phase": phase, "command": command, "outcome": outcome, "refusal": refusal,
             "truth_time_s": float(i), "orientation_deg": truth + 0.1, "truth_deg": truth, "grasp_force_n": 6.2,
             "force_band_min_n": 5.5, "force_band_max_n": 8.0, "squeeze_mm": 2.0}
            for i, (phase, command, outcome, refusal, truth) in enumerate(presses)]


def good_ticks(steps):
    """A tick per press and one between, each executed press starting a move checked by s_g_turn."""
    ticks = []
    for s in steps:
        started = s["outcome"] == "turned"
        ticks.append({"tick": len(ticks), "event": "turn_started" if started else "none",
                      "s_g_turn": True if started else None})
        ticks.append({"tick": len(ticks), "event": "none", "s_g_turn": None})
    return ticks


def good_truth(steps):
    return [{"t_s": s["truth_time_s"], "dropped": False, "dropped_at_s": None} for s in steps]


class Recording:
    def __init__(self):
        self.steps = good_session()
        self.ticks = good_ticks(self.steps)
        self.truth = good_truth(self.steps)

    def press(self, phase, index):
        """The index-th press of a phase (negative from its end)."""
        return [s for s in self.steps if s["phase"] == phase][index]

    def refuse_first(self, phase, index, refusal):
        """The index-th press of a phase refused once for `refusal`, and the same press made again
        after it; ticks and truth follow the new session."""
        pressed = self.press(phase, index)
        at = self.steps.index(pressed)
        before = self.steps[at - 1]
        refused = dict(pressed, outcome="refused", refusal=refusal, truth_deg=before["truth_deg"],
                       orientation_deg=before["orientation_deg"])
        self.steps.insert(at, refused)
        for i, s in enumerate(self.steps):
            s["press"], s["truth_time_s"] = i, float(i)
        self.ticks = good_ticks(self.steps)
        self.truth = good_truth(self.steps)

    def judge(self, directory):
        with open(os.path.join(directory, "sdh-teleopd.toml"), "w", encoding="ascii") as f:
            f.write(f"[params]\nturn_step_deg = {STEP_DEG}\n")
        with open(os.path.join(directory, "steps.csv"), "w", newline="", encoding="ascii") as f:
            out = csv.DictWriter(f, COLUMNS)
            out.writeheader()
            out.writerows(self.steps)
        for name, records in (("telemetry.jsonl", self.ticks), ("truth.jsonl", self.truth)):
            with open(os.path.join(directory, name), "w", encoding="utf-8") as f:
                f.writelines(json.dumps(r) + "\n" for r in records)
        return subprocess.run([CHECK, directory, "--limit-refusals", str(LIMIT_REFUSALS)], capture_output=True,
                              text=True, timeout=60)


class CheckExamples(unittest.TestCase):
    def setUp(self):
        self.recording = Recording()
        self.dir = tempfile.TemporaryDirectory()

    def tearDown(self):
        self.dir.cleanup()

    def assert_fails(self, message):
        result = self.recording.judge(self.dir.name)
        self.assertEqual(result.returncode, 1, result.stdout + result.stderr)
        self.assertIn(message, result.stderr)
        self.assertNotIn("ok:", result.stdout)

    def test_a_session_meeting_every_assertion_passes(self):
        result = self.recording.judge(self.dir.name)
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertIn("limits +3.00° true (+3.10° est., friction), -3.00° true (-2.90° est., unreachable)",
                      result.stdout)
        self.assertIn("estimate error max 0.10°; force in band at 100.0% of presses", result.stdout)

    def test_a_recording_not_from_close_to_open(self):
        self.recording.steps.pop()
        self.assert_fails("not a session from close to open")

    def test_a_fall_by_the_truth_before_the_open(self):
        self.recording.truth[5].update(dropped=True, dropped_at_s=4.5)
        self.assert_fails("the object fell at 4.50 s")

    def test_the_daemon_losing_the_object(self):
        self.recording.ticks[7]["event"] = "object_lost"
        self.assert_fails("the daemon lost the object")

    def test_telemetry_with_a_missing_tick(self):
        del self.recording.ticks[9]
        self.assert_fails("the telemetry misses ticks (1 gaps, first after tick 8)")

    def test_a_move_started_without_the_friction_check(self):
        started = [t for t in self.recording.ticks if t["event"] == "turn_started"]
        started[4]["s_g_turn"] = False
        self.assert_fails("1 moves started without passing the friction check")

    def test_an_executed_press_the_telemetry_never_started(self):
        started = [t for t in self.recording.ticks if t["event"] == "turn_started"]
        started[2]["event"] = "none"
        self.assert_fails("presses executed, but the telemetry shows")

    def test_too_few_refusals_at_a_limit(self):
        self.recording.press("ccw_to_limit", -1).update(outcome="turned", refusal="none", truth_deg=3.5,
                                                         orientation_deg=3.6)
        self.assert_fails("ccw_to_limit: the session did not end in 3 refusals at a limit (0: [])")

    def test_refusals_for_a_reason_that_is_not_a_limit(self):
        self.recording.press("cw_to_limit", -2)["refusal"] = "stale_input"
        self.assert_fails("cw_to_limit: the session did not end in 3 refusals at a limit")

    def test_the_object_moving_while_turns_are_refused(self):
        self.recording.press("ccw_to_limit", -1)["truth_deg"] = 3.1
        self.assert_fails("ccw_to_limit: the object moved 0.100° while 3 turns were refused")

    def test_a_limit_too_close_to_the_grasp(self):
        for s in self.recording.steps:
            if s["phase"] == "cw_to_limit" and s["truth_deg"] <= -2.0:
                s["truth_deg"] = s["orientation_deg"] = -1.4
        self.assert_fails("cw_to_limit: the limit at -1.40° (true) is within ±1.5°")

    def test_an_alternating_press_the_object_did_not_follow(self):
        self.recording.press("alternating", 2)["truth_deg"] = -0.8
        self.assert_fails("alternating press 20 (ccw) was not followed: turned, the object turned +0.200° its way, "
                          "under a third of the 1.000° an executed press turned it at the median")

    def test_an_alternating_press_refused_for_a_slip_and_pressed_again_passes(self):
        self.recording.refuse_first("alternating", 1, "slip")
        result = self.recording.judge(self.dir.name)
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertIn("1 alternating presses pressed again after a refusal", result.stdout)

    def test_an_alternating_press_refused_at_a_limit_fails_though_pressed_again(self):
        self.recording.refuse_first("alternating", 1, "friction")
        self.assert_fails("alternating press 19 (cw) was not followed: refused")

    def test_an_alternating_press_refused_for_a_slip_and_not_pressed_again_fails(self):
        self.recording.press("alternating", -1).update(outcome="refused", refusal="slip", truth_deg=0.0)
        self.recording.ticks = good_ticks(self.recording.steps)
        self.assert_fails("alternating press 21 (cw) was not followed: refused")

    def test_an_estimate_two_degrees_off(self):
        self.recording.press("leave_limit", 0)["orientation_deg"] = 0.0
        self.assert_fails("the estimate +0.00° is 2.00° off the truth at press 16")

    def test_the_grasp_force_out_of_band_too_often(self):
        for s in self.recording.steps[:4]:
            s["grasp_force_n"] = 8.0  # F_max itself is out of (F_min, F_max)
        self.assert_fails("the grasp force in its band (or at the squeeze limit) at 81.8% of the presses")

    def test_a_grip_below_its_band_at_the_squeeze_limit_counts_as_held(self):
        for s in self.recording.steps[:4]:
            s["grasp_force_n"], s["squeeze_mm"] = 4.5, 6.0  # the shipped max_squeeze_mm
        result = self.recording.judge(self.dir.name)
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertIn("force in band at 100.0% of presses", result.stdout)


if __name__ == "__main__":
    unittest.main()
