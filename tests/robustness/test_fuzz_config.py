"""Issue 5: >= 1000 mutated run configs (key deletions, type changes, out-of-range values,
unknown and duplicate keys, truncated and binary YAML) through config loading. None may crash
or hang; every invalid one is a bad-input error whose message names the key that was broken or
the file. All configs go through chute-config-fuzz (the loader of `chute validate`, many files
in one process), and a sample of them through real `chute validate` processes (exit code 2)."""
import copy
import json
import random
import re
import subprocess

import pytest
import yaml

from robustlib import write

# The docs/design.md §2 example with its defaults: deleting any key but particles.phi leaves a config
# that means the same, so deletions never mask or create the error a mutation targets.
BASE = {
    "seed": 1,
    "box": {"lx": 0.05, "ly": 0.05, "lz": 0.05},
    "walls": {"lo": "flat-rough", "hi": "bumpy-smooth"},
    "particles": {"diameter": 0.002, "polydispersity": 0.10, "density": 2500.0, "phi": 0.35,
                  "release_speed": 0.01},
    "contact": {"kappa_n": 1.57e6, "kappa_t": 2.06e6, "gamma_n": 0.285, "gamma_t": 0.326, "mu": 0.5},
    "bumpy": {"diameter": 0.002, "spacing": 0.002},
    "gravity": [0.0, -9.81, 0.0],
    "time": {"dt": 1.0e-6, "t_end": 1.0},
    "output": {"sample_every": 1.0e-3, "wall_layer": 0.004, "profile_bins": 25,
               "profile_every": 0.1, "snapshots": [0.0, 0.5, 1.0], "checkpoint_every": 300.0},
}

NAN, INF = float("nan"), float("inf")
OUT_OF_RANGE = [
    (("time", "dt"), v) for v in (-1e-6, 0.0, 1e-3, 5e-5, NAN, INF)
] + [
    (("time", "t_end"), v) for v in (0.0, -1.0, NAN)
] + [
    (("particles", "phi"), v) for v in (1.2, -0.1, 0.0, 0.9, NAN, INF)
] + [
    (("particles", "polydispersity"), v) for v in (1.5, 1.0, -0.1, NAN)
] + [
    (("particles", "density"), v) for v in (0.0, -2500.0, NAN)
] + [
    (("particles", "diameter"), v) for v in (0.0, -0.002, NAN)
] + [
    (("particles", "release_speed"), v) for v in (-1.0, NAN)
] + [
    (("box", k), v) for k in ("lx", "ly", "lz") for v in (0.0, -0.05, NAN)
] + [
    (("contact", k), v) for k in ("kappa_n", "kappa_t", "gamma_n", "gamma_t", "mu")
    for v in (-1.0, NAN)
] + [
    (("contact", "kappa_n"), 0.0),
    (("bumpy", "diameter"), 0.0), (("bumpy", "diameter"), -0.002), (("bumpy", "spacing"), 0.0),
    (("bumpy", "spacing"), -0.002),
    (("output", "sample_every"), 0.0), (("output", "sample_every"), -1e-3),
    (("output", "sample_every"), 1e-9),
    (("output", "wall_layer"), 1.0), (("output", "wall_layer"), 0.0),
    (("output", "wall_layer"), -0.004),
    (("output", "profile_bins"), 0), (("output", "profile_bins"), -3),
    (("output", "profile_every"), 0.0015), (("output", "profile_every"), 0.0),
    (("output", "snapshots"), [2.0]), (("output", "snapshots"), [-0.5]),
    (("output", "snapshots"), [0.5, 0.5]), (("output", "snapshots"), [NAN]),
    (("output", "checkpoint_every"), 0.0), (("output", "checkpoint_every"), -1.0),
    (("gravity",), [0.0, -9.81]), (("gravity",), [0.0, -9.81, 0.0, 1.0]), (("gravity",), [0.0, NAN, 0.0]),
    (("gravity",), [INF, 0.0, 0.0]),
    (("seed",), -1),
]

WRONG_NUMBER = ["fast", [1, 2], {"a": 1}, True, "1.0.0", "0x", ""]
WRONG_STRING = [3, [1], {"a": 1}, "smooth", "flat_rough", ""]
WRONG_LIST = ["down", 9.81, ["a", "b", "c"], {"x": 0}]
UNKNOWN_NAMES = ["sed", "boxx", "timestep", "phi", "dtt", "lw", "snapshot", "phi_target", "mu_r",
                 "left", "Seed", "kappa"]


def leaves(cfg, prefix=()):
    for k, v in cfg.items():
        if isinstance(v, dict):
            yield from leaves(v, prefix + (k,))
        else:
            yield prefix + (k,)


def set_at(cfg, path, value):
    node = cfg
    for k in path[:-1]:
        node = node[k]
    node[path[-1]] = value


def delete_at(cfg, path):
    node = cfg
    for k in path[:-1]:
        node = node[k]
    del node[path[-1]]


def dump(cfg, flow=False):
    return yaml.safe_dump(cfg, sort_keys=False, default_flow_style=True if flow else None,
                          allow_unicode=True, width=10**6)


def random_deletions(cfg, rng, keep, n_max=3):
    """Deletes up to n_max optional leaves (their defaults are their values in BASE)."""
    candidates = [p for p in leaves(cfg) if p != keep and p[:len(keep)] != keep
                  and p != ("particles", "phi")]
    for path in rng.sample(candidates, rng.randint(0, n_max)):
        delete_at(cfg, path)


def with_initial(cfg, keep_phi, file="p.csv"):
    cfg = copy.deepcopy(cfg)
    if not keep_phi:
        del cfg["particles"]["phi"]
    cfg["particles"]["initial"] = {"file": file}
    return cfg


def billion_laughs(levels=9):
    """Nested aliases that expand to 9**levels scalars if anything walks them naively."""
    lines = ["l0: &l0 [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]"]
    for i in range(1, levels):
        lines.append(f"l{i}: &l{i} [" + ", ".join([f"*l{i - 1}"] * 9) + "]")
    lines.append(f"gravity: *l{levels - 1}")
    return "\n".join(lines) + "\n"


def generate(rng):
    """(name, bytes, expectation) with expectation ("key", leaf) | ("file",) | ("ok",) |
    ("file_or_key", leaf)."""
    cases = []

    def add(kind, data, expect):
        cases.append((f"{kind}-{len(cases):05d}", data, expect))

    all_leaves = list(leaves(BASE))
    for _ in range(400):
        path, value = rng.choice(OUT_OF_RANGE)
        cfg = copy.deepcopy(BASE)
        set_at(cfg, path, value)
        random_deletions(cfg, rng, path)
        add("range", dump(cfg).encode(), ("key", path[-1]))
    for _ in range(300):
        path = rng.choice(all_leaves + [("box",), ("time",), ("output",), ("walls",), ("contact",)])
        old = BASE
        for k in path:
            old = old[k]
        if isinstance(old, dict):
            value = rng.choice(["big", [1, 2], 7])
        elif isinstance(old, list):
            value = rng.choice(WRONG_LIST)
        elif isinstance(old, str):
            value = rng.choice(WRONG_STRING)
        else:
            value = rng.choice(WRONG_NUMBER + ([1.5, "abc"] if path == ("seed",) else []))
            if path == ("output", "profile_bins") and rng.random() < 0.3:
                value = 2.5
        cfg = copy.deepcopy(BASE)
        set_at(cfg, path, value)
        random_deletions(cfg, rng, path)
        add("type", dump(cfg).encode(), ("key", path[-1]))
    for _ in range(150):
        cfg = copy.deepcopy(BASE)
        section = rng.choice([None, "box", "walls", "particles", "contact", "bumpy", "time", "output"])
        name = rng.choice(UNKNOWN_NAMES)
        target = cfg if section is None else cfg[section]
        if name in target:
            name += "_x"
        target[name] = rng.choice([1, 0.5, "x", [1]])
        random_deletions(cfg, rng, (section or name,))
        add("unknown", dump(cfg).encode(), ("key", name))
    for _ in range(100):
        cfg = copy.deepcopy(BASE)
        delete_at(cfg, ("particles", "phi"))
        random_deletions(cfg, rng, ("particles", "phi"), n_max=6)
        add("nophi", dump(cfg).encode(), ("key", "phi"))
    flow = dump(BASE, flow=True).encode()
    for _ in range(150):
        add("truncflow", flow[:rng.randint(1, len(flow) - 2)], ("file",))
    block = dump(BASE).encode()
    for _ in range(80):
        # A cut block config may still be valid (it ends between keys): never a crash, and if
        # it is refused, the message names the file.
        add("truncblock", block[:rng.randint(0, len(block) - 1)], ("maybe",))
    for _ in range(100):
        add("binary", bytes(rng.getrandbits(8) for _ in range(rng.randint(1, 400))), ("file",))
    for _ in range(100):
        at = rng.randint(0, len(block))
        junk = bytes(rng.getrandbits(8) for _ in range(rng.randint(1, 16)))
        add("splice", block[:at] + junk + block[at:], ("maybe",))
    for _ in range(50):
        cfg = copy.deepcopy(BASE)
        random_deletions(cfg, rng, ("particles", "phi"), n_max=8)
        add("valid", dump(cfg).encode(), ("ok",))
    text = dump(BASE)
    specials = [
        ("dupkey", text.replace("dt: 1.0e-06", "dt: 1.0e-06, dt: 2.0e-06"), ("key", "dt")),
        ("dupseed", "seed: 2\n" + text, ("key", "seed")),
        ("multidoc", text + "---\n" + text, ("file",)),
        ("empty", "", ("file_or_key", "phi")),
        ("blank", "\n\n   \n", ("file_or_key", "phi")),
        ("comment", "# nothing here\n", ("file_or_key", "phi")),
        ("scalar", "42\n", ("file",)),
        ("list", "- 1\n- 2\n", ("file",)),
        ("deepflow", "seed: " + "[" * 20000 + "]" * 20000 + "\n", ("file_or_key", "seed")),
        ("unclosed", "seed: " + "[" * 100000 + "\n", ("file",)),
        ("deepmap", "box: " + "{a: " * 5000 + "1" + "}" * 5000 + "\n", ("file_or_key", "box")),
        ("tabs", text.replace("  ", "\t"), ("file",)),
        ("nul", text[:40] + "\0" + text[40:], ("maybe",)),
        ("bom16", text.encode("utf-16").decode("latin-1"), ("maybe",)),
        ("badutf8", text.replace("flat-rough", "flat-\xff\xferough"), ("key", "lo")),
        ("anchors", text + "extra: &a [1, 2]\n", ("key", "extra")),
        ("laughs", billion_laughs(), ("maybe",)),
        ("alias_value", "seed: *nowhere\n" + text, ("file_or_key", "seed")),
        ("hugenum", text.replace("seed: 1", "seed: " + "9" * 400), ("key", "seed")),
        ("hugefloat", text.replace("dt: 1.0e-06", "dt: 1e999999"), ("key", "dt")),
        ("initial_and_phi", dump(with_initial(BASE, keep_phi=True)), ("key", "initial")),
        # Over-damped contact: reported through its consequence, dt above t_c / 10.
        ("overdamped", text.replace("gamma_n: 0.285", "gamma_n: 1.0e6"), ("key", "gamma_n|dt")),
        ("bigparticles", text.replace("diameter: 0.002, poly", "diameter: 0.06, poly"),
         ("key", "diameter|box")),
    ]
    for name, data, expect in specials:
        add(name, data.encode("latin-1") if isinstance(data, str) and name in ("bom16", "badutf8")
            else (data.encode() if isinstance(data, str) else data), expect)
    return cases


def judge(expect, status, message, path):
    """None if the outcome is right, else what is wrong."""
    if status not in ("ok", "input_error"):
        return f"not a bad-input error but {status}: {message}"
    if expect == ("ok",):
        return None if status == "ok" else f"valid config refused: {message}"
    if expect == ("maybe",) and status == "ok":
        return None
    if status == "ok":
        return "accepted although invalid"
    names_file = path in message
    without_path = message.replace(path, "")
    if expect[0] == "key":  # "a|b": either name will do (an error reported through its consequence)
        named = any(k in without_path for k in expect[1].split("|"))
        return None if named else f"message does not name '{expect[1]}': {message}"
    if expect[0] == "file_or_key":
        return None if names_file or expect[1] in without_path else f"names neither file nor '{expect[1]}': {message}"
    return None if names_file else f"message does not name the file: {message}"


def judge_json(expect, stderr):
    """None if the last line of stderr is the bad-input JSON diagnostic with the right key (issue
    30, item 4; docs/engine.md): a key with the broken one's name as a part (time.dt for dt, box.lx
    for box) for a key error, null for a file error (either for file_or_key), else what is wrong."""
    try:
        diag = json.loads(stderr.rstrip("\n").rsplit("\n", 1)[-1])
    except json.JSONDecodeError:
        return f"the last line of stderr is not JSON: {stderr[-300:]!r}"
    if (diag.get("exit_code"), diag.get("kind")) != (2, "bad-input"):
        return f"diagnostic {diag}"
    return judge_key(expect, diag.get("key"), diag.get("message", ""))


def judge_key(expect, key, message):
    """None if an InputError's config key (None: no key) fits the broken part, else what is
    wrong. Random bytes may parse as a mapping: then the key is its unknown key, as the message
    quotes it."""
    if expect[0] == "key":
        leaves = expect[1].split("|")
        ok = key is not None and any(re.search(r"(^|\.)" + re.escape(k) + r"($|\.|\[)", key) for k in leaves)
        return None if ok else f"diagnostic key {key!r}, expected one with a part {expect[1]!r}"
    if expect[0] == "file":
        ok = key is None or f"unknown key '{key}'" in message
        return None if ok else f"diagnostic key {key!r} for a file error, expected null"
    return None


@pytest.fixture(scope="module")
def corpus(tmp_path_factory):
    d = tmp_path_factory.mktemp("fuzz")
    cases = []
    for name, data, expect in generate(random.Random(20261215)):
        path = d / f"{name}.yaml"
        path.write_bytes(data)
        cases.append((str(path), expect))
    return d, cases


def test_at_least_1000_mutated_configs_are_refused_cleanly(corpus, config_fuzz):
    d, cases = corpus
    assert len(cases) >= 1000
    listing = write(d / "list.txt", "\n".join(p for p, _ in cases) + "\n")
    try:
        proc = subprocess.run([config_fuzz, "--list", listing], capture_output=True, timeout=120)
    except subprocess.TimeoutExpired as e:
        done = (e.stdout or b"").count(b"\n")
        pytest.fail(f"chute-config-fuzz hung (> 120 s) after {done} configs; "
                    f"stuck on {cases[min(done, len(cases) - 1)][0]}")
    stdout = proc.stdout.decode("utf-8", errors="replace")
    lines = stdout.split("\n")[:-1]  # not splitlines(): messages may echo \x1c, \x85 ...
    if proc.returncode != 0 or len(lines) != len(cases):
        culprit = cases[len(lines)][0] if len(lines) < len(cases) else "?"
        pytest.fail(f"chute-config-fuzz died (exit {proc.returncode}) after {len(lines)} of "
                    f"{len(cases)} configs; first unanswered: {culprit}\n{proc.stderr[-2000:]!r}")
    problems = []
    for (path, expect), line in zip(cases, lines):
        got_path, status, message, key = (line.split("\t") + ["", "", ""])[:4]
        assert got_path == path
        why = judge(expect, status, message, path) or (
            judge_key(expect, key or None, message) if status == "input_error" else None)
        if why:
            problems.append(f"{path.rsplit('/', 1)[-1]}: {why}")
    assert not problems, f"{len(problems)} of {len(cases)} configs mishandled:\n" + "\n".join(problems[:40])


def test_sample_through_real_chute_validate_exits_2_naming_key_or_file(corpus, chute):
    """One process per config for a stratified sample: exit code 2, no crash, no hang."""
    _, cases = corpus
    by_kind = {}
    for path, expect in cases:
        if expect in (("ok",), ("maybe",)):
            continue  # a valid config would go on to pack 8000 particles
        by_kind.setdefault(path.rsplit("/", 1)[-1].split("-")[0], []).append((path, expect))
    rng = random.Random(7)
    sample = []
    for kind, items in sorted(by_kind.items()):
        sample += rng.sample(items, min(len(items), 4))
    problems = []
    for path, expect in sample:
        try:
            proc = subprocess.run([chute, "validate", path], capture_output=True, text=True,
                                  errors="replace", timeout=30)
        except subprocess.TimeoutExpired:
            problems.append(f"{path}: chute validate hung (> 30 s)")
            continue
        if proc.returncode != 2:
            problems.append(f"{path}: exit {proc.returncode}, expected 2; stderr: {proc.stderr[-300:]}")
            continue
        why = judge(expect, "input_error", proc.stderr, path) or judge_json(expect, proc.stderr)
        if why:
            problems.append(f"{path}: {why}")
    assert len(sample) >= 40
    assert not problems, f"{len(problems)} of {len(sample)} real validations wrong:\n" + "\n".join(problems)


@pytest.mark.parametrize("content", [None, "x,y,z\n1,2\n", "\x00\xff\xfe binary"])
def test_missing_or_broken_particles_file_exits_2_naming_it(tmp_path, chute, content):
    """initial.file is read by `chute validate` (the batch loader stops before reading it)."""
    csv = tmp_path / "particles.csv"
    if content is not None:
        csv.write_bytes(content.encode("latin-1"))
    cfg = write(tmp_path / "config.yaml", dump(with_initial(BASE, keep_phi=False, file=str(csv))))
    proc = subprocess.run([chute, "validate", cfg], capture_output=True, text=True,
                          errors="replace", timeout=30)
    assert proc.returncode == 2, f"exit {proc.returncode}; stderr: {proc.stderr[-500:]}"
    assert "particles.csv" in proc.stderr, f"message does not name the file: {proc.stderr[-500:]}"
