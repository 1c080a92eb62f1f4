"""Record the kick model's outputs as the reference of tests/test_kick_model_reference.py.

The reference (kick_model_reference.json) was recorded from the kick model as it was before it
moved into the C++ core (a Python engine of its own, commit 62c87c2), so that the core's
implementation is held to the numbers the tables printed before. Regenerate only to add cases,
and say so in the commit:

    python tests/data/make_kick_model_reference.py > tests/data/kick_model_reference.json

Floats are written by json (repr: full precision); infinities become null, as in Table.to_dict().
"""

import json

import numpy as np

import divecore
from divecore import kick_model as km

FIVE = [(1.5, 5, 100.0), (2.5, 3, 100.0), (1.0, 1, 100.0), (3.5, 3, 100.0), (1.5, 4, 37.5)]
NINE = [(1.5, 5, 100.0), (1.5, 12, 100.0), (2.5, 7, 100.0), (1.0, 2, 100.0), (1.5, 1, 100.0), (2.5, 9, 37.5)]
LS = (100.0, 37.5)
GRID = np.linspace(0.0, 0.75, 31).tolist()  # seconds: more than two periods T_3 at l = 100
FAILING = [("five_stage", (1.5, 6)), ("nine_stage", (1.5, 13)), ("five_stage", (0.1, 1)), ("nine_stage", (0.1, 1)),
           ("max_twists", (0.1, "nine-stage")), ("max_twists", (0.1, "five-stage"))]


def stages(sequence):
    return [[s.kind, s.code, s.duration] for s in sequence]


def record(name, body):
    out = {"five_stage": [], "nine_stage": [], "som2twi": [], "five_stage_sequence": [], "nine_stage_sequence": [],
           "som2twi_sequence": [], "max_twists": [], "kick_timing_maximum": [], "kick_timing_curve": [],
           "wobbling_threshold": [], "coefficients": {}, "errors": []}
    for m, n, l in FIVE:
        out["five_stage"].append({"args": [m, n, l], "table": km.five_stage(m, n, l, body).to_dict()})
        out["five_stage_sequence"].append({"args": [m, n, l], "stages": stages(km.five_stage_sequence(m, n, l, body))})
    for m, n, l in NINE:
        out["nine_stage"].append({"args": [m, n, l], "table": km.nine_stage(m, n, l, body).to_dict()})
        out["nine_stage_sequence"].append({"args": [m, n, l], "stages": stages(km.nine_stage_sequence(m, n, l, body))})
    for l in LS:
        out["som2twi"].append({"args": [l], "table": km.som2twi(l, body).to_dict()})
        for root, tau1, tau11 in ((0, 0.0, 0.0), (1, 0.3, 0.05)):
            out["som2twi_sequence"].append({"args": [l, root, tau1, tau11],
                                            "stages": stages(km.som2twi_sequence(l, body, root, tau1, tau11))})
        for kick in ("HU", "HL"):
            out["kick_timing_maximum"].append({"args": [kick, l], "value": list(km.kick_timing_maximum(kick, l, body))})
            out["kick_timing_curve"].append({"args": [kick, l], "tau3": GRID,
                                             "value": km.kick_timing_curve(np.array(GRID), kick, l, body).tolist()})
            out["wobbling_threshold"].append({"args": [kick, l], "value": km.wobbling_threshold(kick, l, body)})
    for mech in ("five-stage", "nine-stage"):
        for m in (1.0, 1.5, 2.5, 3.5):
            for l in (100.0, 37.0):
                out["max_twists"].append({"args": [m, mech, l], "value": km.max_twists(m, mech, l, body)})
    out["coefficients"] = {"five": km.five_stage_coefficients(body), "nine": km.nine_stage_coefficients(body)}
    for fn, args in FAILING:
        try:
            getattr(km, fn)(*args, body=body)
        except ValueError as e:
            out["errors"].append({"call": fn, "args": list(args), "message": str(e)})
        else:
            raise AssertionError(f"{fn}{args} did not fail")
    return out


def main():
    bodies = {"frohlich": divecore.Body.frohlich(), "frohlich_from_parts": divecore.frohlich_from_parts()}
    data = {"grid": GRID, "bodies": {name: record(name, body) for name, body in bodies.items()}}
    print(json.dumps(data, indent=None, separators=(",", ":"), allow_nan=False))


if __name__ == "__main__":
    main()
