#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""tools/robustness/fit-uncertainty on a synthetic press log whose uncertainty was made with known
coefficients and whose error drifts by known amounts: it must recover the coefficients the log was
"run" with, and its fitted choice must keep the error within the uncertainty + 0.25° after the
coverage asked for. Usage: test_fit_uncertainty.py FIT_UNCERTAINTY"""

import random
import re
import subprocess
import sys
import tempfile

HEADER = ("episode,family,mass_g,mu_true,press,executed,refusal,turn_deg,cone_use,slip_seen,slip_seen_mm,"
          "force_adjusted,estimated_deg,true_deg,uncertainty_deg,trusted,error_deg\n")
RUN_WITH = (0.05, 0.6, 0.5, 0.2)  # a, b, c °/mm, d
STEP_DEG = 0.25


def synthetic_log(path):
    rng = random.Random(5)
    a, b, c, d = RUN_WITH
    with open(path, "w") as f:
        f.write(HEADER)
        for episode in range(60):
            uncertainty = error = 0.0
            for press in range(150):
                executed = rng.random() < 0.5
                cone = rng.random() if executed else 0.0
                turn = STEP_DEG if executed else 0.0
                refusal = "" if executed else rng.choice(["friction", "pad_edge"])
                slip_mm = rng.random() if rng.random() < 0.02 else 0.0
                uncertainty += (a + b * cone) * turn + c * slip_mm + (d * STEP_DEG if refusal == "friction" else 0.0)
                # Steps near the cone's edge drift, and a refused press at it creeps.
                drift = cone * turn * rng.random() + (0.03 * rng.random() if refusal == "friction" else 0.0)
                error += drift
                f.write(f"{episode},box,100,0.5,{press},{int(executed)},{refusal},{turn},{cone},{int(slip_mm > 0)},"
                        f"{slip_mm},0,{turn},{turn + drift},{uncertainty},{int(uncertainty <= 2.0)},{error}\n")


def main():
    with tempfile.NamedTemporaryFile(suffix=".csv") as log:
        synthetic_log(log.name)
        out = subprocess.run([sys.argv[1], log.name, "--coverage", "0.97"], capture_output=True, text=True,
                             check=True).stdout
    print(out)
    found = re.search(r"as run: uncertainty = (\S+)·Σ\|Δφ\| \+ (\S+)·Σ cone_use·\|Δφ\| \+ (\S+)°/mm·Σ slip "
                      r"\+ (\S+)·Σ\|Δφ refused\|", out)
    assert found, "no recovered coefficients"
    for got, want in zip(map(float, found.groups()), RUN_WITH):
        assert abs(got - want) < 1e-6, f"recovered {found.groups()}, run with {RUN_WITH}"
    stated = re.search(r"stated: .* after (\S+)% of presses", out)
    assert stated, "no fitted choice"
    assert float(stated.group(1)) <= 3.0, f"the fitted choice leaves {stated.group(1)}% beyond"


if __name__ == "__main__":
    main()
