"""A hostile-input campaign against the CLI: the shipped scenarios mutated at random (hostile
values at random leaves, keys removed or added, numbers scaled far out of range) under every
command, some with hostile flag values.

    /usr/bin/python3 scripts/hostile_campaign.py build/bin/adrcert 1000

The contract checked for every case: exit 0 or 2 (1 is for write failures, not provoked
here); exit 2 prints exactly one line "adrcert: error: ..." on stderr and nothing on stdout;
no control bytes on stderr; no "nan" printed unless the input had it; at most 30 s. Prints
the cases, how many met the contract, the exit codes, the worst time and the peak RSS of
any run, then the first failures. Fixed seed: the same cases every run.
"""
import glob, json, os, random, re, resource, subprocess, sys, tempfile, time

cli = sys.argv[1]
n_cases = int(sys.argv[2]) if len(sys.argv) > 2 else 1000
rng = random.Random(34)
root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
scen = [json.load(open(p)) for p in
        sorted(glob.glob(os.path.join(root, "notebooks-data/scenarios/**/*.json"), recursive=True))]
HOSTILE = [1e308, -1e308, -1, 0, 1e-320, 5e-324, 1e15, 1e16, -0.0, "x", "", [], {}, None, True,
           [1, 2, 3], [[1]], "\x1b[2J", "a\nb", "\u0000", 2**63, -2**63, 1e9, 1e-9, [0.0] * 40,
           "nan", "inf", {"a": 1}, "é" * 3000]
def leaves(o, path=()):
    if isinstance(o, dict):
        for k, v in o.items(): yield from leaves(v, path + (k,))
    elif isinstance(o, list):
        for i, v in enumerate(o): yield from leaves(v, path + (i,))
    else:
        yield path
def setp(o, path, v):
    for p in path[:-1]: o = o[p]
    o[path[-1]] = v
def delp(o, path):
    for p in path[:-1]: o = o[p]
    if isinstance(o, dict): del o[path[-1]]
def mutate(s):
    s = json.loads(json.dumps(s))
    ls = list(leaves(s))
    for _ in range(rng.choice([1, 1, 2, 3])):
        kind = rng.random()
        path = rng.choice(ls) if ls else ()
        if not path: break
        if kind < 0.6: setp(s, path, rng.choice(HOSTILE))
        elif kind < 0.75: delp(s, path)
        elif kind < 0.9:
            v = s
            for p in path[:-1]: v = v[p]
            if isinstance(v, dict): v[rng.choice(["plnt", "k\x1b", "T ", "\u2028"])] = 1
        else:
            x = s
            for p in path[:-1]: x = x[p]
            try: x[path[-1]] = x[path[-1]] * rng.choice([1e6, 1e-6, -1, 1e12])
            except Exception: pass
    return s
COMMANDS = [["certify"], ["bandwidth"], ["simulate"], ["crosscheck", "--max-seconds", "5"],
            ["region", "--omega", "1:100:8", "--kappa", "0.01:1:4", "--no-margins"],
            ["tune", "--max-seconds", "3"]]
FLAGS = [["--kappa", rng_v] for rng_v in ["1e-300", "-1", "abc", "1e9", "0.1", "nan"]] + \
        [["--omega-max", "1e12"], ["--points-per-decade", "0"], ["--output-rate", "1e7"],
         ["--max-seconds", "0"], ["--max-seconds", "inf"], ["--threads", "999"], []]
worst_t, met, failed = (0, ""), 0, []
codes = {}
with tempfile.TemporaryDirectory() as d:
    for case in range(n_cases):
        s = mutate(rng.choice(scen))
        text = json.dumps(s, allow_nan=True)
        f = os.path.join(d, "s.json"); open(f, "w").write(text)
        cmd = rng.choice(COMMANDS)
        flags = rng.choice(FLAGS) if rng.random() < 0.3 else []
        if flags and flags[0] in ("--kappa", "--omega-max", "--points-per-decade") and cmd[0] != "bandwidth": flags = []
        if flags and flags[0] == "--output-rate" and cmd[0] != "simulate": flags = []
        if flags and flags[0] == "--threads" and cmd[0] != "region": flags = []
        if flags and flags[0] == "--max-seconds" and cmd[0] in ("certify", "bandwidth"): flags = []
        argv = [cli] + cmd + flags + ["--json" if rng.random() < 0.5 else "--quiet", f]
        t0 = time.perf_counter()
        p = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        try:
            out, err = p.communicate(timeout=30)
            timed_out = False
        except subprocess.TimeoutExpired:
            p.kill(); out, err = p.communicate(); timed_out = True
        dt = time.perf_counter() - t0
        why = []
        codes[p.returncode] = codes.get(p.returncode, 0) + 1
        if timed_out: why.append("timeout")
        if p.returncode not in (0, 2): why.append(f"exit {p.returncode}")
        e = err.decode("utf-8", "replace")
        if p.returncode == 2:
            if not (e.startswith("adrcert: error: ") and e.count("\n") == 1): why.append("not one error line")
            if out: why.append("stdout on error")
        if any(ord(c) < 32 and c not in "\n\t" for c in e): why.append("control byte")
        if "nan" in (out + err).decode("utf-8", "replace").lower() and "nan" not in (text + " ".join(flags)).lower():
            # JSON null is fine; a printed nan is not (ignore words like "finance")
            if re.search(rb"\bnan\b", (out + err).lower()): why.append("nan printed")
        if dt > worst_t[0]: worst_t = (dt, " ".join(cmd + flags))
        if why: failed.append((case, why, " ".join(cmd + flags), e[:200], text[:200]))
        else: met += 1
    print(f"cases {n_cases}, met the contract {met}, worst time {worst_t[0]:.2f} s ({worst_t[1]}), "
          f"peak RSS of any child {resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss} KiB, exit codes {codes}")
    for f in failed[:20]: print(f)
