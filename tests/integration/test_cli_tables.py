#!/usr/bin/python3
"""`ringguard tables`, `ringguard tables merge` and `ringguard inspect`, as an engineer runs them.

Usage: test_cli_tables.py <ringguard> <source dir>
On the shipped optical-engine configuration with a coarse ring grid, a coarse sapphire mesh and
a small ring-table grid (--grid 8,4,3,2) it checks, reading the files with h5py (independent of
the C++ reader):
 - determinism: two runs give the same bytes in every dataset and the same checksums; only the
   created_utc attribute may differ;
 - sharding: shards 1/2 and 0/2 merged give exactly the unsharded run's datasets;
 - progress with an ETA on stderr, a line every ~5 % when stderr is not a terminal;
 - inspect (text and --json) against what h5py sees: schema version, config hash, every dataset
   with its shape, units and byte size; --config checks the hash;
 - inspect on damaged files (a flipped byte in the ring values, a NaN, a shard offered as an
   artefact): non-zero exit with the loader's specific message;
 - the error paths: a missing shard, a bad --shard, a configuration without [sapphire], an
   unwritable output — clear message, exit code, no file left.
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cli_common  # noqa: E402

RG, SRC = sys.argv[1], sys.argv[2]
GRID = "8,4,3,2"
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)


def text(x):
    return x.decode() if isinstance(x, bytes) else str(x)


def run(*args):
    return subprocess.run([RG] + list(args), capture_output=True, text=True)


def datasets(path):
    """{path: (dtype, shape, raw bytes, checksum attribute, units attribute)} of every dataset."""
    out = {}
    with h5py.File(path, "r") as f:
        def visit(name, obj):
            if isinstance(obj, h5py.Dataset):
                a = obj[()]
                out["/" + name] = (str(obj.dtype), obj.shape, np.asarray(a).tobytes(),
                                   text(obj.attrs.get("checksum", "")),
                                   text(obj.attrs.get("units", "")))
        f.visititems(visit)
    return out


def root_attrs(path):
    with h5py.File(path, "r") as f:
        return {k: text(v) for k, v in f.attrs.items()}


def same_datasets(a, b, what):
    da, db = datasets(a), datasets(b)
    check(sorted(da) == sorted(db), "%s: same dataset paths" % what)
    for p in da:
        if p in db:
            check(da[p] == db[p], "%s: %s identical (type, shape, bytes, checksum)" % (what, p))
    ra, rb = root_attrs(a), root_attrs(b)
    for k in ra:
        if k != "created_utc":
            check(ra[k] == rb.get(k), "%s: root attribute %s equal" % (what, k))
    return da


with tempfile.TemporaryDirectory() as tmp:
    cfg = cli_common.coarse_config(SRC, tmp, {"mesh_n_theta": "24", "mesh_n_z": "20",
                                              "mesh_n_r": "3"})
    a, b = os.path.join(tmp, "a.h5"), os.path.join(tmp, "b.h5")

    p = run("tables", "-c", cfg, "-o", a, "--grid", GRID, "--json")
    check(p.returncode == 0, "tables exit code %d: %s" % (p.returncode, p.stderr[-800:]))
    s = json.loads(p.stdout)
    lines = [l for l in p.stderr.splitlines() if l.startswith("ring tables [")]
    check(len(lines) >= 10 and "100%" in lines[-1] and "ETA" in lines[-1],
          "progress: a line every ~5 %% with an ETA (%d lines)" % len(lines))
    check(len(lines) <= 22, "progress not chattier than every ~5 %% (%d lines)" % len(lines))
    check(not os.path.exists(a + ".partial"), "no .partial file left")
    check(s["kind"] == "artefact" and s["file_bytes"] == os.path.getsize(a), "json summary")
    # 8 film x (4 supply + 1) x 4 gas x 5 squeeze section solves.
    check(s["solves"] == 8 * 5 * 4 * 5, "solves %d" % s["solves"])

    # Determinism: a second run, one thread.
    p = run("tables", "-c", cfg, "-o", b, "--grid", GRID, "--threads", "1", "-q")
    check(p.returncode == 0, "second run: %s" % p.stderr[-500:])
    check(p.stderr == "", "-q: no progress")
    ds = same_datasets(a, b, "two runs")
    check(root_attrs(a)["checksum"] == root_attrs(b)["checksum"], "same root checksum")

    # Shards, merged out of order.
    s0, s1, m = (os.path.join(tmp, n) for n in ("s0.h5", "s1.h5", "merged.h5"))
    for i, path in ((1, s1), (0, s0)):
        p = run("tables", "-c", cfg, "-o", path, "--grid", GRID, "--shard", "%d/2" % i, "--json")
        check(p.returncode == 0, "shard %d: %s" % (i, p.stderr[-500:]))
        check(json.loads(p.stdout)["kind"] == "shard", "shard %d json" % i)
        check(root_attrs(path)["schema"] == "ringguard.tables_shard", "shard schema")
    check(os.path.getsize(s1) < os.path.getsize(s0), "only shard 0 carries the common data")
    p = run("tables", "merge", s1, s0, "-o", m, "--json")
    check(p.returncode == 0, "merge: %s" % p.stderr[-500:])
    same_datasets(a, m, "merged vs unsharded")
    check(root_attrs(m)["checksum"] == root_attrs(a)["checksum"], "merged: same root checksum")

    # inspect, text and JSON, against h5py.
    p = run("inspect", a)
    check(p.returncode == 0, "inspect exit %d: %s" % (p.returncode, p.stderr))
    for want in ("schema            ringguard.artefact 1.2", "config_hash       " + s["config_hash"],
                 "ring upstroke     X 8", "/ring/upstroke/values  float32 [8, 4, 4, 5, 4]  [1]  "
                 "10240 B", "every check of the daemon's loader passed", "sapphire drive"):
        check(want in p.stdout, "inspect text shows %r" % want)
    p = run("inspect", a, "--json")
    check(p.returncode == 0, "inspect --json exit")
    j = json.loads(p.stdout)
    check(j["ok"] is True, "inspect --json ok")
    art = j["artefact"]
    check(art["schema_version"] == "1.2" and art["config_hash"] == s["config_hash"], "json header")
    check(art["created_utc"] == root_attrs(a)["created_utc"], "json creation time")
    check(art["file_bytes"] == os.path.getsize(a), "json file size")
    listed = {d["path"]: d for d in art["datasets"]}
    check(sorted(listed) == sorted(ds), "json lists every dataset h5py sees")
    for path, (dtype, shape, raw, checksum, units) in ds.items():
        d = listed.get(path)
        if d is None:
            continue
        check(tuple(d["dims"]) == tuple(shape), "%s shape" % path)
        check(d["units"] == units and d["checksum"] == checksum, "%s units and checksum" % path)
        check(d["bytes"] == len(raw), "%s bytes" % path)
    check(art["ring"]["upstroke"]["supply_nodes"] == 4 and
          art["ring"]["downstroke"]["supply_nodes"] == 1, "json ring grids")
    p = run("inspect", a, "--config", cfg)
    check(p.returncode == 0 and "config hash matches" in p.stdout, "inspect --config, same")
    other = cli_common.coarse_config(SRC, tmp, {"mesh_n_theta": "24", "mesh_n_z": "20",
                                                "mesh_n_r": "3", "max_cycles": "3"}, "other.toml")
    p = run("inspect", a, "--config", other, "--json")
    check(p.returncode == 1 and json.loads(p.stdout)["error"] == "config_hash_mismatch",
          "inspect --config, another configuration: %s" % p.stdout[-300:])

    # Damaged files.
    flipped = os.path.join(tmp, "flipped.h5")
    shutil.copy(a, flipped)
    with h5py.File(flipped, "r") as f:
        offset = f["/ring/upstroke/values"].id.get_offset()
    with open(flipped, "r+b") as f:
        f.seek(offset + 4 * 101)
        byte = f.read(1)
        f.seek(offset + 4 * 101)
        f.write(bytes([byte[0] ^ 0x01]))
    p = run("inspect", flipped)
    check(p.returncode == 1 and "checksum_mismatch" in p.stderr and
          "/ring/upstroke/values" in p.stderr, "inspect flipped byte: %s" % p.stderr)
    nan = os.path.join(tmp, "nan.h5")
    shutil.copy(a, nan)
    with h5py.File(nan, "r+") as f:
        v = f["/ring/downstroke/values"]
        x = v[()]
        x[1, 0, 2, 3, 0] = np.nan
        v[...] = x
    p = run("inspect", nan, "--json")
    j = json.loads(p.stdout)
    check(p.returncode == 1 and j["error"] == "non_finite" and
          "[1, 0, 2, 3, 0]" in j["message"], "inspect NaN: %s" % p.stdout)
    p = run("inspect", s0)
    check(p.returncode == 1 and "ring-table shard" in p.stderr and "tables merge" in p.stderr,
          "inspect on a shard: %s" % p.stderr)

    # Error paths.
    out = os.path.join(tmp, "never.h5")
    p = run("tables", "merge", s1, "-o", out)
    check(p.returncode == 2 and "0/2" in p.stderr and "missing" in p.stderr,
          "merge without shard 0: %s" % p.stderr)
    check(not os.path.exists(out) and not os.path.exists(out + ".partial"), "no file left")
    p = run("tables", "-c", cfg, "-o", out, "--shard", "2/2")
    check(p.returncode == 2 and "--shard 2/2" in p.stderr, "bad --shard: %s" % p.stderr)
    p = run("tables", "-c", cfg, "-o", out, "--grid", "8,1,3,2")
    check(p.returncode == 2 and "--grid" in p.stderr, "bad --grid: %s" % p.stderr)
    iron = cli_common.coarse_config(SRC, tmp, {"enabled": "false"}, "iron.toml")
    p = run("tables", "-c", iron, "-o", out)
    check(p.returncode == 2 and "sapphire" in p.stderr, "no [sapphire]: %s" % p.stderr)
    p = run("tables", "-c", cfg, "-o", os.path.join(tmp, "no_such_dir", "x.h5"))
    check(p.returncode == 3 and "cannot write" in p.stderr, "unwritable: %s" % p.stderr)
    check(not os.path.exists(out), "no output after errors")
    p = run("tables", "--help")
    check(p.returncode == 0 and "Exit codes" in p.stdout and "--shard" in p.stdout, "tables --help")
    p = run("inspect", "--help")
    check(p.returncode == 0 and "Exit codes: 0 valid, 1 invalid" in p.stdout, "inspect --help")

print("%d failures" % len(failures))
sys.exit(1 if failures else 0)
