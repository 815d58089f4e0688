"""Writes rtamt's offline discrete-time robustness on the BENCH.md trace.

For every formula of FORMULAS below (F1-F5 of BENCH.md and a few more over
both signals), the robustness rtamt computes at every position of the
SplitMix64 trace of BENCH.md (period 1, N observations), as JSON:

    {"n": N, "rtamt": VERSION, "u0": u_0, "u1": u_1,
     "formulas": [{"name": NAME, "rtamt": TEXT, "values": [v_0, ...]}, ...]}

Values are JSON numbers printed with Python's repr (shortest round trip),
or the strings "inf" / "-inf". `tests/rtamt.rs` compares them with
`tbt_core::robustness::signal`. Run through `make_fixture.sh`, which
installs rtamt from PyPI.
"""

import json
import sys
from importlib.metadata import version

import rtamt

SEED = 42
GAMMA = 0x9E3779B97F4A7C15
MASK = (1 << 64) - 1


def splitmix64(k):
    z = (SEED + (k + 1) * GAMMA) & MASK
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & MASK
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & MASK
    return z ^ (z >> 31)


def uniform(k):
    # (z >> 11) * 2^-53, exact in a double.
    return (splitmix64(k) >> 11) * 2.0**-53


F5 = " and ".join(f"(eventually[0,10](x >= {0.5 + 0.05 * k:.2f}))" for k in range(10))

# name, rtamt text (the Rust test builds the same formulas with tbt-core).
FORMULAS = [
    ("F1", "eventually[0,10](x >= 0.9)"),
    ("F2", "always[0,10](x <= 0.95)"),
    ("F3", "(x >= 0.5) until[0,10] (y >= 0.9)"),
    ("F3_phi_at_l", "(x >= 0.5) until[0,10] ((x >= 0.5) and (y >= 0.9))"),
    ("F4", "always[0,50](eventually[0,10](x >= 0.9))"),
    ("F5", F5),
    ("G1", "always[2,8](x + y <= 1.5)"),
    ("G2", "(eventually[0,5](x >= 0.9)) -> (always[1,4](y <= 0.8))"),
    ("G3", "not(eventually[3,7](y > 0.95))"),
    ("G4", "(x >= 0.2) until[2,6] (y >= 0.8)"),
    ("G5", "always[0,20]((eventually[0,5](x >= 0.9)) or (eventually[0,5](y >= 0.9)))"),
    ("G6", "eventually[0,10](abs(x - y) <= 0.01)"),
    ("G7", "(x >= 0.3) and (y < 0.6)"),
]


def number(v):
    if v == float("inf"):
        return "inf"
    if v == -float("inf"):
        return "-inf"
    return v


def main():
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 2000
    out = sys.argv[2] if len(sys.argv) > 2 else "fixture.json"
    times = list(range(n))
    xs = [uniform(2 * i) for i in range(n)]
    ys = [uniform(2 * i + 1) for i in range(n)]
    formulas = []
    for name, text in FORMULAS:
        spec = rtamt.StlDiscreteTimeSpecification()
        spec.declare_var("x", "float")
        spec.declare_var("y", "float")
        spec.spec = text
        spec.parse()
        rob = spec.evaluate({"time": times, "x": xs, "y": ys})
        assert [t for t, _ in rob] == times, name
        formulas.append({"name": name, "rtamt": text, "values": [number(v) for _, v in rob]})
    doc = {"n": n, "rtamt": version("rtamt"), "u0": uniform(0), "u1": uniform(1), "formulas": formulas}
    with open(out, "w") as f:
        json.dump(doc, f, separators=(",", ":"))
        f.write("\n")


if __name__ == "__main__":
    main()
