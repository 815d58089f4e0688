"""Times rtamt and stlrom on the BENCH.md signal workload, next to tbt.

    python3 tbt-core/benches/peers/robustness_peers.py [--n N] [--stlrom-n M]
        [--criterion DIR]

For each of F1-F5 of BENCH.md it computes the robustness at every position
of the SplitMix64 trace (period 1):

* rtamt (PyPI `rtamt`): offline discrete-time evaluation of the whole trace,
  N observations (default 2 * 10^4);
* stlrom (PyPI `stlrom`, piecewise-constant interpolation): every sample
  added, then the robustness evaluated at every position, M observations
  (default 2000: its evaluation at one time scans the signal from there);
  and, separately, "stlrom once": N samples added and one value computed,
  at time 0 (not the signal workload: shown for its cost of taking samples).
  stlrom 0.3.0 (the latest release on PyPI) crashes (bus error or
  segmentation fault) evaluating until at a position whose window runs past
  the last sample (F3 at position N - 10 on); such a cell reads "crash".

It prints samples per second (median of 3 runs) and, when criterion results
of `cargo bench -p tbt-core --bench robustness` are found under DIR (default
target/criterion), tbt's samples per second (its median, N = 10^6) and the
ratio tbt / peer. `run_peers.sh` installs the two packages.
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import time

SEED = 42
GAMMA = 0x9E3779B97F4A7C15
MASK = (1 << 64) - 1


def uniform(k):
    z = (SEED + (k + 1) * GAMMA) & MASK
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & MASK
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & MASK
    z ^= z >> 31
    return (z >> 11) * 2.0**-53


def trace(n):
    return [uniform(2 * i) for i in range(n)], [uniform(2 * i + 1) for i in range(n)]


F5_TERMS = [f"{0.5 + 0.05 * k:.2f}" for k in range(10)]

RTAMT = {
    "F1": "eventually[0,10](x >= 0.9)",
    "F2": "always[0,10](x <= 0.95)",
    "F3": "(x >= 0.5) until[0,10] (y >= 0.9)",
    "F4": "always[0,50](eventually[0,10](x >= 0.9))",
    "F5": " and ".join(f"(eventually[0,10](x >= {c}))" for c in F5_TERMS),
}

STLROM = {
    "F1": "ev_[0,10] (x[t] >= 0.9)",
    "F2": "alw_[0,10] (x[t] <= 0.95)",
    "F3": "(x[t] >= 0.5) until_[0,10] (y[t] >= 0.9)",
    "F4": "alw_[0,50] (ev_[0,10] (x[t] >= 0.9))",
    "F5": " and ".join(f"(ev_[0,10] (x[t] >= {c}))" for c in F5_TERMS),
}


def median_time(run, repeat=3):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        run()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def rtamt_rate(name, xs, ys):
    import rtamt

    n = len(xs)
    data = {"time": list(range(n)), "x": xs, "y": ys}

    def run():
        spec = rtamt.StlDiscreteTimeSpecification()
        spec.declare_var("x", "float")
        spec.declare_var("y", "float")
        spec.spec = RTAMT[name]
        spec.parse()
        out = spec.evaluate(data)
        assert len(out) == n

    return n / median_time(run)


def stlrom_driver(name, xs, ys):
    import stlrom

    d = stlrom.STLDriver()
    d.parse_string(f"signal x, y\nphi := {STLROM[name]}\n")
    d.set_interpol("PREVIOUS")
    for i, (x, y) in enumerate(zip(xs, ys)):
        d.add_sample([float(i), x, y])
    return d


def stlrom_signal_rate(name, xs, ys):
    n = len(xs)

    def run():
        m = stlrom_driver(name, xs, ys).get_monitor("phi")
        out = [m.eval_rob(float(i)) for i in range(n)]
        assert len(out) == n

    return n / median_time(run, repeat=1)


def stlrom_once_rate(name, xs, ys):
    n = len(xs)

    def run():
        stlrom_driver(name, xs, ys).get_monitor("phi").eval_rob(0.0)

    return n / median_time(run)


def isolated(kind, name, n):
    """Runs one stlrom measurement in a child process: stlrom 0.3.0 crashes
    evaluating until where the window runs past the last sample, and a crash
    must not end the table. Returns the rate, or the string "crash"."""
    out = subprocess.run([sys.executable, __file__, "--one", kind, name, str(n)], capture_output=True, text=True)
    if out.returncode != 0:
        return "crash"
    return float(out.stdout.strip().splitlines()[-1])


def tbt_rate(criterion, group, name, n=1_000_000):
    path = os.path.join(criterion, group, name, "new", "estimates.json")
    try:
        with open(path) as f:
            ns = json.load(f)["median"]["point_estimate"]
    except OSError:
        return None
    return n / (ns * 1e-9)


def fmt(rate):
    if isinstance(rate, str):
        return rate
    return "-" if rate is None else f"{rate:,.0f}"


def ratio(a, b):
    if a is None or b is None or isinstance(b, str):
        return "-"
    return f"{a / b:,.1f}x"


def available(module):
    try:
        __import__(module)
        return True
    except ImportError:
        print(f"{module} is not installed: its columns are left out (run_peers.sh installs it)")
        return False


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=20_000)
    ap.add_argument("--stlrom-n", type=int, default=2000)
    ap.add_argument("--criterion", default="target/criterion")
    ap.add_argument("--formulas", default="F1,F2,F3,F4,F5")
    ap.add_argument("--one", nargs=3, metavar=("KIND", "NAME", "N"), help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.one:
        kind, name, n = args.one
        xs, ys = trace(int(n))
        rate = stlrom_signal_rate(name, xs, ys) if kind == "all" else stlrom_once_rate(name, xs, ys)
        print(rate)
        return
    xs, ys = trace(args.n)
    sx, sy = xs[: args.stlrom_n], ys[: args.stlrom_n]
    has_rtamt, has_stlrom = available("rtamt"), available("stlrom")
    print(f"samples/s; rtamt offline N={args.n}; stlrom at every position N={args.stlrom_n}, "
          f"stlrom once (t=0) N={args.n}; tbt N=10^6 (criterion median)")
    head = ["", "tbt offline", "tbt online", "rtamt", "stlrom all", "stlrom once",
            "offline/rtamt", "offline/stlrom all"]
    print(" | ".join(head))
    for name in args.formulas.split(","):
        off = tbt_rate(args.criterion, "robustness_offline", name)
        onl = tbt_rate(args.criterion, "robustness_online", name)
        r = rtamt_rate(name, xs, ys) if has_rtamt else None
        s_all = isolated("all", name, len(sx)) if has_stlrom else None
        s_once = isolated("once", name, len(xs)) if has_stlrom else None
        row = [name, fmt(off), fmt(onl), fmt(r), fmt(s_all), fmt(s_once),
               ratio(off, r), ratio(off, s_all)]
        print(" | ".join(row), flush=True)


if __name__ == "__main__":
    main()
