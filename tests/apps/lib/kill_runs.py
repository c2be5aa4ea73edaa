#!/usr/bin/env python3
"""Fault injection (issue 13): `reckon compare` and `reckon batch` killed at random moments.

Usage: kill_runs.py RECKON DATA TMP [COMPARE_KILLS BATCH_KILLS]

For each command, on the sample study with small options: two clean runs (options A and B) give the reference
outputs and a run's duration; then KILLS runs, alternating A and B into one output folder, each sent SIGKILL or
SIGTERM at a moment drawn uniformly over 1.2 times the measured duration (some runs finish). After each one, every output folder must hold
exactly the previous complete set (the same files, the same bytes as recorded before the run) or a complete new one
(every output its run.json lists, with that checksum, and nothing else). A run that finishes must leave no
temporary behind (what killed runs left is removed by the next run). Finally a rerun with A completes and its
outputs equal the clean run's, byte for byte, run records aside.

The moments come from a seeded generator; the seed is printed, and RECKON_KILL_SEED=S reruns the same moments (the
run's timing still varies with the machine's load).
"""
import hashlib
import json
import os
import random
import shutil
import signal
import subprocess
import sys
import time

RECORDS = ("run.json", "batch.run.json")  # Run records: times and command lines, which differ between runs.


def sha256(path):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def is_temporary(name):
    return ".tmp." in name or ".old." in name


def snapshot(folder):
    """{relative path: sha256} of every file under folder (empty if it does not exist), temporaries aside: a killed
    run may leave them (temporaries() finds them), and they are never outputs."""
    files = {}
    for root, dirs, names in os.walk(folder):
        dirs[:] = [d for d in dirs if not is_temporary(d)]
        for n in names:
            if not is_temporary(n):
                p = os.path.join(root, n)
                files[os.path.relpath(p, folder)] = sha256(p)
    return files


def without_records(files):
    return {f: h for f, h in files.items() if os.path.basename(f) not in RECORDS}


def temporaries(folder):
    """Paths under folder, or beside it, whose name marks a run's temporary (NAME.tmp.PID, NAME.old.PID)."""
    found = []
    parent = os.path.dirname(folder)
    name = os.path.basename(folder)
    for n in os.listdir(parent):
        if n.startswith(name + ".") and is_temporary(n):
            found.append(os.path.join(parent, n))
    for root, dirs, names in os.walk(folder):
        for n in dirs + names:
            if is_temporary(n):
                found.append(os.path.join(root, n))
    return sorted(found)


def complete_set(files, prefix=""):
    """Why `files` (a snapshot, paths under prefix) is not a complete new set by its run.json, or ""."""
    record_path = prefix + "run.json"
    if record_path not in files:
        return "no run.json"
    with open(os.path.join(complete_set.root, record_path)) as f:
        record = json.load(f)
    listed = {prefix + o["file"]: o["sha256"] for o in record["results"].get("outputs", [])}
    if not listed:
        return "run.json lists no outputs"
    for f, h in listed.items():
        if files.get(f) != h:
            return f"{f}: listed with sha256 {h[:12]}..., found {files.get(f, 'nothing')}"
    extra = sorted(set(files) - set(listed) - {record_path})
    if extra:
        return f"files that run.json does not list: {extra}"
    return ""


def check_folder(what, files, before, prefix=""):
    """The folder (files under prefix) holds the previous complete set or a complete new one; returns which."""
    if files == before:
        return "previous"
    why = complete_set(files, prefix)
    if why:
        fail(f"{what}: neither the previous complete set nor a complete new one ({why})\n"
             f"before: {sorted(before)}\nafter:  {sorted(files)}")
    return "new"


def fail(message):
    print("FAIL: " + message, flush=True)
    sys.exit(1)


def run(args, expect=0):
    start = time.monotonic()
    p = subprocess.run(args, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=300)
    if p.returncode != expect:
        fail(f"{' '.join(args)}: exit status {p.returncode}, expected {expect}\n{p.stdout.decode(errors='replace')}")
    return time.monotonic() - start


def kill_at(args, delay_s, sig):
    """Starts args, sends sig after delay_s (unless it has finished); returns its exit status and output."""
    p = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    try:
        p.wait(timeout=delay_s)
    except subprocess.TimeoutExpired:
        p.send_signal(sig)
    out, _ = p.communicate(timeout=300)
    return p.returncode, out.decode(errors="replace")


def split_batch(files):
    """A batch's output: {method folder 'ID/METHOD/': its files} and the top-level files."""
    folders, top = {}, {}
    for f, h in files.items():
        parts = f.split(os.sep)
        if len(parts) == 3:
            folders.setdefault(parts[0] + "/" + parts[1] + "/", {})[f] = h
        else:
            top[f] = h
    return folders, top


class Scenario:
    """One command killed again and again into one folder."""

    def __init__(self, name, reckon, tmp, argv_a, argv_b, out_arg):
        self.name, self.reckon, self.tmp = name, reckon, tmp
        self.argv = {"A": argv_a, "B": argv_b}
        self.out = os.path.join(tmp, name)
        self.out_arg = out_arg

    def command(self, which, out):
        return [self.reckon] + self.argv[which] + [self.out_arg, out]

    def references(self):
        self.refs, duration = {}, 0.0
        for which in "AB":
            ref = os.path.join(self.tmp, f"{self.name}-ref{which}")
            duration = max(duration, run(self.command(which, ref)))
            self.refs[which] = without_records(snapshot(ref))
        return duration

    def check(self, what, before):
        complete_set.root = self.out
        after = snapshot(self.out)
        if self.name == "compare":
            return check_folder(what, after, before), after
        folders_after, top_after = split_batch(after)
        folders_before, top_before = split_batch(before)
        kinds = set()
        for folder in sorted(set(folders_after) | set(folders_before)):
            kinds.add(check_folder(f"{what}, {folder}", folders_after.get(folder, {}),
                                   folders_before.get(folder, {}), folder))
        # The summary is written whole: it is one of the two references' (or the previous one).
        summary = "summary.csv"
        if summary in top_after and top_after[summary] not in (self.refs["A"][summary], self.refs["B"][summary]):
            fail(f"{what}: summary.csv is neither option A's nor option B's")
        return ("new" if "new" in kinds else "previous"), after


def exercise(scenario, kills, rng):
    """Kills `kills` runs of the scenario, checking its folder after each; then the final rerun."""
    print(f"--- {scenario.name}", flush=True)
    duration = scenario.references()
    print(f"a clean run takes {duration:.2f} s", flush=True)
    run(scenario.command("A", scenario.out))
    before = snapshot(scenario.out)
    which = "A"
    for k in range(kills):
        which = "B" if which == "A" else "A"
        sig = rng.choice([signal.SIGKILL, signal.SIGTERM])
        delay = rng.uniform(0.0, 1.2 * duration)
        rc, out = kill_at(scenario.command(which, scenario.out), delay, sig)
        what = f"{scenario.name} {which} sent {sig.name} after {delay:.3f} s (exit status {rc})"
        if rc not in (0, -sig):
            fail(f"{what}: unexpected exit status\n{out}")
        kind, before = scenario.check(what, before)
        left = temporaries(scenario.out)
        if rc == 0 and left:
            fail(f"{what}: a run that completed left temporaries: {left}")
        print(f"{what}: {kind} set, {len(left)} temporaries left", flush=True)
    run(scenario.command("A", scenario.out))
    left = temporaries(scenario.out)
    if left:
        fail(f"{scenario.name}: the rerun left temporaries: {left}")
    final = without_records(snapshot(scenario.out))
    if final != scenario.refs["A"]:
        differ = sorted(set(final.items()) ^ set(scenario.refs["A"].items()))
        fail(f"{scenario.name}: the rerun's outputs differ from a clean run's: {differ[:10]}")
    print(f"{scenario.name}: the rerun completed and equals a clean run", flush=True)


def main():
    reckon, data, tmp = sys.argv[1], sys.argv[2], sys.argv[3]
    kills = [int(k) for k in sys.argv[4:6]] if len(sys.argv) > 5 else [8, 16]
    seed = int(os.environ.get("RECKON_KILL_SEED", str(time.time_ns() % 1000000)))
    print(f"seed {seed} (RECKON_KILL_SEED={seed} draws the same moments); {kills[0]} kills of compare, "
          f"{kills[1]} of batch", flush=True)
    rng = random.Random(seed)
    shutil.rmtree(tmp, ignore_errors=True)
    os.makedirs(tmp)
    study = os.path.join(data, "sample")
    fast = ["--no-figures", "--fixes-per-hour", "12", "--threads", "1"]
    compare = Scenario("compare", reckon, tmp, ["compare", study] + fast + ["--seed", "1"],
                       ["compare", study] + fast + ["--seed", "2"], "--out")
    batch = Scenario("batch", reckon, tmp, ["batch", study, "--method", "dcdr,smoother", "--fixes-per-hour", "12"],
                     ["batch", study, "--method", "dcdr,smoother", "--fixes-per-hour", "6"], "--out")
    start = time.monotonic()
    for scenario, k in ((compare, kills[0]), (batch, kills[1])):
        exercise(scenario, k, rng)
    print(f"done in {time.monotonic() - start:.0f} s", flush=True)


if __name__ == "__main__":
    main()
