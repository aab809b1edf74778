#!/usr/bin/env python3
"""cargo-mutants on the engine, one area of files at a time, each judged by its own tests.

The areas and their tests are in areas.toml beside this script; the mutants' filters
(which files, which functions are skipped) are in .cargo/mutants.toml. cargo-mutants runs
in place (the tree's own target/ and incremental build), so do not edit the tree while it
runs; every mutated file is restored when it stops.

    python3 tests/mutants/mutate.py list                  # areas, files and mutant counts
    python3 tests/mutants/mutate.py run FILE...           # every mutant of these files
    python3 tests/mutants/mutate.py run --area fog        # every mutant of an area
                                          [--seconds N]   # stopped after N s
    python3 tests/mutants/mutate.py diff [BASE] [--seconds N] [--skip-baseline]
                                                          # the mutants in `git diff BASE`

BASE defaults to the commit in tests/mutants/landed: the last one CI passed, so `diff` with
no BASE tests what a submission changed. Update that file when a submission lands.

`run` and `diff` print a table (caught, missed, unviable, timeouts per file) and each
missed mutant; the full logs are in target/mutants/<area>/mutants.out/. `diff` exits 2
when a mutant was missed and 0 otherwise, also when it stopped at its time bound (the
mutants it did not reach are counted). Missed mutants are killed by a new test or argued
in equivalent.md; an argued one is skipped by an `exclude_re` line in .cargo/mutants.toml.
"""

import argparse
import fnmatch
import json
import os
import pathlib
import re
import signal
import subprocess
import sys
import time
import tomllib

ROOT = pathlib.Path(__file__).resolve().parents[2]
AREAS = ROOT / "tests/mutants/areas.toml"
CONFIG = ROOT / ".cargo/mutants.toml"
LANDED = ROOT / "tests/mutants/landed"
OUT = ROOT / "target/mutants"
# A mutant whose tests run past this is a timeout (an endless loop): the slowest area's
# tests take about 90 s in a debug build on 2 cores.
TEST_TIMEOUT_S = 240
BUILD_TIMEOUT_S = 600


CARGO_MUTANTS_VERSION = "27.0.0"


def ensure_cargo_mutants():
    """Installs cargo-mutants (the version these options were written for) when missing."""
    found = subprocess.run(["cargo", "mutants", "--version"], cwd=ROOT, capture_output=True,
                           text=True, check=False)
    if found.returncode == 0:
        return
    print(f"mutants: installing cargo-mutants {CARGO_MUTANTS_VERSION}", flush=True)
    subprocess.run(["cargo", "install", "cargo-mutants", "--version", CARGO_MUTANTS_VERSION,
                    "--locked"], check=True)


def load():
    areas = tomllib.loads(AREAS.read_text())
    config = tomllib.loads(CONFIG.read_text())
    return areas, config


def matches(path, globs):
    return any(fnmatch.fnmatchcase(path, g) or fnmatch.fnmatchcase(path, g.replace("**/", ""))
               for g in globs)


def area_of(path, areas):
    """(name, test targets, skip list, slow test targets, golden scenes) of the area owning
    `path`; the skip list is None when the area does not run the unit tests."""
    owner = next((a for a in areas["area"] if matches(path, a["files"])), None)
    name = owner["name"] if owner else "default"
    owner = owner or areas["default"]
    skip = areas["unit"]["skip"] if owner.get("unit_tests") else None
    return name, owner["tests"], skip, owner.get("slow_tests", []), owner.get("golden_scenes")


def area_env(scenes):
    """The environment an area's tests run in: its `golden_scenes` (None: all) narrow the
    golden test to the scenes that use the area's code (ENGINE_GOLDEN_SCENES)."""
    env = dict(os.environ)
    # a stray export must not narrow the goldens, nor let them be rewritten from a mutant
    env.pop("ENGINE_GOLDEN_SCENES", None)
    env.pop("ENGINE_UPDATE_GOLDEN", None)
    if scenes:
        env["ENGINE_GOLDEN_SCENES"] = ",".join(scenes)
    return env


def examined(path, config):
    return matches(path, config["examine_globs"]) and not matches(path, config["exclude_globs"])


def group(files, areas, config):
    """Files grouped by area, the ones .cargo/mutants.toml does not examine dropped."""
    groups = {}
    for f in files:
        if examined(f, config):
            name, *judges = area_of(f, areas)
            groups.setdefault(name, (tuple(judges), []))[1].append(f)
    return groups


def cargo_mutants(name, judges, files, config, extra, deadline, first_baseline):
    """Runs cargo-mutants on `files`, judged by `judges` = (test targets, unit-test skip
    list or None, golden scenes or None), after the judges' baseline when
    `first_baseline`; returns the finished mutants (`read_outcomes`)."""
    out = OUT / name
    out.mkdir(parents=True, exist_ok=True)
    cmd = ["cargo", "mutants", "--no-config", "--in-place", "--no-shuffle",
           "--timeout", str(TEST_TIMEOUT_S), "--build-timeout", str(BUILD_TIMEOUT_S),
           "--output", str(out)]
    for f in files:
        cmd += ["--file", f]
    for r in config.get("exclude_re", []):
        cmd += ["--exclude-re", r]
    # The judges go to every cargo call (`-C`), the build phase's included: left to
    # itself cargo-mutants 27 builds all of the mutated package's tests first, which
    # doubled the cost of a mutant judged by one scene test (3 s of build against 7 s).
    # Its own baseline ignores `--test-package` (it tests the engine package, where the
    # scene tests are not), so the baseline is run here and cargo-mutants skips its own.
    tests, skip, scenes = judges
    args = ["--package=scene-tests"] + [f"--test={t}" for t in tests]
    trailing = []
    if skip is not None:
        args += ["--package=engine", "--lib"]
        trailing = ["--"] + [a for t in skip for a in ("--skip", t)]
    env = area_env(scenes)
    if first_baseline and not baseline(name, args + trailing, env, deadline, out):
        return []
    cmd += extra + ["--baseline", "skip"]
    cmd += ["--test-package", "scene-tests"]
    cmd += [a for x in args[1:] for a in ("-C", x)]
    if trailing:
        cmd += ["--", *trailing]
    print("+", " ".join(cmd), flush=True)
    originals = {f: (ROOT / f).read_bytes() for f in files}
    remaining = None if deadline is None else max(1, int(deadline - time.time()))
    proc = subprocess.Popen(cmd, cwd=ROOT, env=env)
    try:
        proc.wait(timeout=remaining)
    except subprocess.TimeoutExpired:
        print(f"mutants: area {name} stopped at the time bound", flush=True)
        # cargo-mutants restores the mutated file on an interrupt
        proc.send_signal(signal.SIGINT)
        try:
            proc.wait(timeout=120)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
    finally:
        restore(originals)
    return mark_argued(read_outcomes(out / "mutants.out" / "outcomes.json"), config)


def mark_argued(rows, config):
    """Missed mutants that an `exclude_re` names become ("Argued"): cargo-mutants 27.0.0
    applies neither `--exclude-re` nor `--re` to its struct-field deletions, so an argued
    `delete field ...` mutant is still made and run."""
    argued = [re.compile(r) for r in config.get("exclude_re", [])]
    return [r[:3] + ("Argued",) + r[4:]
            if r[3] == "MissedMutant" and any(a.search(r[2]) for a in argued) else r
            for r in rows]


def baseline(name, args, env, deadline, out):
    """The area's tests on the unmutated tree, logged to `out`/baseline.log: a mutant is
    only judged by tests that pass. False when the time bound came first."""
    cmd = ["cargo", "test", *args]
    print("+ baseline:", " ".join(cmd), flush=True)
    remaining = None if deadline is None else deadline - time.time()
    try:
        done = subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, text=True,
                              check=False, timeout=remaining)
    except subprocess.TimeoutExpired:
        print(f"mutants: area {name}: its baseline did not finish before the time bound")
        return False
    (out / "baseline.log").write_text(done.stdout + done.stderr)
    if done.returncode != 0:
        sys.stderr.write(done.stdout[-4000:] + done.stderr[-4000:])
        sys.exit(f"mutants: area {name}: the unmutated tree fails its tests ({' '.join(cmd)})")
    return True


def restore(originals):
    """Puts back any file a stopped run left mutated (the in-place tree is the user's)."""
    for f, text in originals.items():
        if (ROOT / f).read_bytes() != text:
            (ROOT / f).write_bytes(text)
            print(f"mutants: restored {f}, left mutated by a stopped run", flush=True)


def read_outcomes(path):
    """[(file, line, name, summary)] for the mutants that finished."""
    if not path.exists():
        return []
    data = json.loads(path.read_text())
    rows = []
    for o in data.get("outcomes", []):
        scenario = o.get("scenario")
        if not isinstance(scenario, dict) or "Mutant" not in scenario:
            continue
        m = scenario["Mutant"]
        line = m.get("span", {}).get("start", {}).get("line", 0)
        rows.append((m["file"], line, m.get("name", ""), o["summary"]))
    return rows


KINDS = [("CaughtMutant", "caught"), ("MissedMutant", "missed"), ("Unviable", "unviable"),
         ("Timeout", "timeout"), ("Argued", "argued")]


def report(rows, listed):
    """Prints the per-file table and the missed mutants; returns the number missed."""
    print("\n| file | mutants | caught | missed | unviable | timeout | argued | not reached |")
    print("|---|---|---|---|---|---|---|---|")
    total = {k: 0 for _, k in KINDS}
    for f in sorted(listed):
        done = [r for r in rows if r[0] == f]
        counts = {k: sum(1 for r in done if r[3] == s) for s, k in KINDS}
        slow = sum(1 for r in done if r[3] == "CaughtMutant" and len(r) > 4)
        for k in counts:
            total[k] += counts[k]
        cells = [str(counts[k]) for _, k in KINDS]
        if slow:
            cells[0] += f" ({slow} by the slow tests)"
        print(f"| {f} | {listed[f]} | " + " | ".join(cells) + f" | {listed[f] - len(done)} |")
    missed = [r for r in rows if r[3] == "MissedMutant"]
    for _, _, name, _ in sorted(missed):
        print(f"MISSED {name}")
    print("total: " + ", ".join(f"{v} {k}" for k, v in total.items()), flush=True)
    return len(missed)


def listed_counts(files, config, extra):
    cmd = ["cargo", "mutants", "--no-config", "--list", "--json"]
    for f in files:
        cmd += ["--file", f]
    for r in config.get("exclude_re", []):
        cmd += ["--exclude-re", r]
    cmd += extra
    text = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, check=True).stdout
    counts = {}
    # with --in-diff and nothing to mutate, cargo-mutants prints no JSON at all
    for m in json.loads(text) if text.strip() else []:
        counts[m["file"]] = counts.get(m["file"], 0) + 1
    return counts


def all_files(config):
    files = subprocess.run(["git", "ls-files", "engine/src"], cwd=ROOT, capture_output=True,
                           text=True, check=True).stdout.split()
    return [f for f in files if f.endswith(".rs") and examined(f, config)]


def run_groups(groups, config, extra, deadline, first_baseline=True):
    rows, listed = [], {}
    for name, (tests, files) in sorted(groups.items()):
        counts = listed_counts(files, config, extra)
        if not counts:
            continue
        listed.update(counts)
        if deadline is not None and time.time() >= deadline:
            print(f"mutants: area {name} not reached before the time bound", flush=True)
            continue
        (tests, skip, slow, scenes) = tests
        found = cargo_mutants(name, (tests, skip, scenes), files, config, extra, deadline,
                              first_baseline)
        rows += slow_pass(name, (slow, None, scenes), files, config,
                          (extra, deadline, first_baseline), found)
    return rows, listed


def rust_regex(name):
    """`name` as a Rust regex matching itself (the metacharacters escaped)."""
    return "".join("\\" + c if c in "\\.+*?()|[]{}^$" else c for c in name)


def slow_pass(name, judges, files, config, how, found):
    """The missed mutants of `found` run again against the area's slow tests (`judges`,
    as `cargo_mutants`'; `how` =
    (extra cargo-mutants arguments, deadline, first_baseline)); a mutant they catch
    becomes ("CaughtMutant", by the slow tests)."""
    extra, deadline, first_baseline = how
    slow = judges[0]
    missed = [r[2] for r in found if r[3] == "MissedMutant"]
    if not slow or not missed or (deadline is not None and time.time() >= deadline):
        return found
    print(f"mutants: {len(missed)} missed in {name}, run again against " + " ".join(slow),
          flush=True)
    again = list(extra)
    for m in missed:
        again += ["--re", "^" + rust_regex(m) + "$"]
    second = {r[2]: r[3] for r in cargo_mutants(name + "-slow", judges, files, config,
                                                again, deadline, first_baseline)}
    return [r[:3] + ("CaughtMutant", "slow") if second.get(r[2]) == "CaughtMutant" else r
            for r in found]


def cmd_list(areas, config):
    counts = listed_counts(all_files(config), config, [])
    per_area = {}
    for f, n in counts.items():
        per_area.setdefault(area_of(f, areas)[0], []).append((f, n))
    for name, files in sorted(per_area.items()):
        _, tests, skip, slow, _ = area_of(files[0][0], areas)
        print(f"{name}: {sum(n for _, n in files)} mutants, tests: " + " ".join(tests)
              + (" + unit tests" if skip is not None else "")
              + (", missed ones again: " + " ".join(slow) if slow else ""))
        for f, n in sorted(files):
            print(f"    {n:5} {f}")
    print(f"total: {sum(counts.values())} mutants in {len(counts)} files")


def cmd_run(args, areas, config):
    files = list(args.files)
    if args.area:
        files += [f for f in all_files(config) if area_of(f, areas)[0] == args.area]
    if not files:
        sys.exit("mutants: name files or an --area (see `mutate.py list`)")
    deadline = None if args.seconds is None else time.time() + args.seconds
    rows, listed = run_groups(group(files, areas, config), config, [], deadline)
    report(rows, listed)


def landed_base():
    """The commit in tests/mutants/landed (its first word that is not a comment)."""
    for line in LANDED.read_text().splitlines():
        line = line.split("#")[0].strip()
        if line:
            return line
    sys.exit(f"mutants: {LANDED} names no commit")


def cmd_diff(args, areas, config):
    if args.base is None:
        args.base = landed_base()
    known = subprocess.run(["git", "rev-parse", "--verify", "--quiet", args.base + "^{commit}"],
                           cwd=ROOT, capture_output=True, check=False).returncode == 0
    if not known:
        sys.exit(f"mutants: {args.base} is not a commit of this clone")
    if args.seconds <= 0:
        print("mutants: skipped (--seconds 0)")
        return
    OUT.mkdir(parents=True, exist_ok=True)
    patch = OUT / "diff.patch"
    diff = subprocess.run(["git", "diff", args.base, "--", "engine/src"], cwd=ROOT,
                          capture_output=True, text=True, check=True).stdout
    patch.write_text(diff)
    changed = subprocess.run(["git", "diff", "--name-only", args.base, "--", "engine/src"],
                             cwd=ROOT, capture_output=True, text=True, check=True).stdout.split()
    groups = group([f for f in changed if (ROOT / f).exists()], areas, config)
    if not groups:
        print(f"mutants: no examined engine file changed since {args.base}")
        return
    ensure_cargo_mutants()
    extra = ["--in-diff", str(patch)]
    deadline = time.time() + args.seconds
    rows, listed = run_groups(groups, config, extra, deadline, not args.skip_baseline)
    if not listed:
        print(f"mutants: the change since {args.base} makes no mutants")
        return
    if report(rows, listed):
        print("mutants: kill each missed mutant with a test, or argue it in "
              "tests/mutants/equivalent.md and exclude it in .cargo/mutants.toml")
        sys.exit(2)


def main():
    os.environ.setdefault("XDG_RUNTIME_DIR", f"/tmp/xdg-runtime-{os.getuid()}")
    os.makedirs(os.environ["XDG_RUNTIME_DIR"], mode=0o700, exist_ok=True)
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = parser.add_subparsers(dest="command", required=True)
    sub.add_parser("list", help="areas, files and mutant counts")
    run = sub.add_parser("run", help="every mutant of some files or an area")
    run.add_argument("files", nargs="*")
    run.add_argument("--area")
    run.add_argument("--seconds", type=int, help="time bound, s (default none)")
    diff = sub.add_parser("diff", help="the mutants in the diff from BASE to the tree")
    diff.add_argument("base", nargs="?", help="a commit (default: tests/mutants/landed)")
    diff.add_argument("--seconds", type=int, default=1800, help="time bound, s (default 1800)")
    diff.add_argument("--skip-baseline", action="store_true",
                      help="skip the unmutated test run (the suite just passed)")
    args = parser.parse_args()
    areas, config = load()
    if args.command != "diff":
        ensure_cargo_mutants()
    if args.command == "list":
        cmd_list(areas, config)
    elif args.command == "run":
        cmd_run(args, areas, config)
    else:
        cmd_diff(args, areas, config)


if __name__ == "__main__":
    main()
