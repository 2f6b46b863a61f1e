#!/usr/bin/env python3
"""Shares of a `perf record` of a cleft binary, by solver stage.

    perf record -F 199 -o run.perf -- target/release/cleft cleft-test ... --json
    python3 scripts/perf_stages.py run.perf target/release/cleft

The release profile keeps line tables (`debug = "line-tables-only"`), and most of the solver
is inlined into a few rayon closures, so symbol names say little. Each sample's address is
resolved with `addr2line -i` to its chain of inlined frames, and the sample is put in a stage
by the innermost frame that lies in this workspace's `crates/` (so a `sqrt` inlined from the
standard library into the film kernel counts as the film kernel). Samples outside the binary
(kernel, libc) are listed as such. A second table splits the contact stage by the outermost
function of `crates/contact` on the chain (the entry the stage called), using the source line
to name closures. The stage rules are the ones in `stage()` below; PERFORMANCE.md ("Clefting
test") gives the figures this produced.
"""
import bisect
import collections
import re
import subprocess
import sys


def samples(data, binary):
    """Counts per file address of the binary, and per outside object."""
    out = subprocess.run(
        ["perf", "script", "-i", data, "--no-demangle", "-F", "ip,sym,symoff,dso"],
        capture_output=True, text=True, check=True).stdout
    syms = {}
    nm = subprocess.run(["nm", binary], capture_output=True, text=True, check=True).stdout
    for line in nm.splitlines():
        p = line.split()
        if len(p) == 3:
            syms.setdefault(p[2], int(p[0], 16))
    inside, outside = collections.Counter(), collections.Counter()
    name = binary.rsplit("/", 1)[-1]
    for line in out.splitlines():
        m = re.match(r"\s*[0-9a-f]+ (\S+)\+0x([0-9a-f]+) \((.*)\)", line)
        if m and m.group(3).endswith(name) and m.group(1) in syms:
            inside[syms[m.group(1)] + int(m.group(2), 16)] += 1
        elif line.strip():
            obj = m.group(3).rsplit("/", 1)[-1] if m else "unknown"
            outside[obj] += 1
    return inside, outside


def inline_chains(binary, addrs):
    """addr2line's inline chain (innermost first) of every address: [(function, file:line)]."""
    # A sentinel address 0 after each one marks where its chain ends.
    text = "".join(f"{a:x}\n0\n" for a in addrs)
    res = subprocess.run(["addr2line", "-i", "-f", "-C", "-e", binary], input=text,
                         capture_output=True, text=True, check=True).stdout.splitlines()
    chains, cur = [], []
    for fn, loc in zip(res[0::2], res[1::2]):
        if fn == "??" and loc.startswith("??:0"):
            chains.append(cur)
            cur = []
        else:
            cur.append((fn, loc))
    return chains


def in_bar_loop(path, line):
    """Whether `line` of `solver/assembly.rs` is in the bar loop of the element pass (from
    `let bars = &model.bars;` to the gather that follows it)."""
    if path not in _bars:
        start = end = 0
        try:
            with open(path) as f:
                for i, text in enumerate(f, 1):
                    if "let bars = &model.bars;" in text and not start:
                        start = i
                    elif start and not end and "if pressure.is_some()" in text:
                        end = i
        except OSError:
            pass
        _bars[path] = (start, end)
    start, end = _bars[path]
    return start <= line <= end and start > 0


_bars = {}


def stage(path, fn, bar_loop=False):
    """The solver stage of a frame in this workspace (`path` relative to `crates/`;
    `bar_loop`: the frame is in the element pass's bar loop)."""
    if path.startswith("contact/") or path.endswith("solver/contact_stage.rs"):
        return "contact stage"
    if path.endswith("core/src/loads.rs"):
        return "gas pressure per triangle (fused into the element pass)"
    if path.endswith("solver/assembly.rs") and re.search(r"add_to|node_internal|gather", fn):
        return "gather of corner forces into nodes"
    if path.endswith("element/bar.rs") or path.endswith("materials/src/cable.rs") or bar_loop:
        return "tendon bars"
    if path.startswith("materials/") or path.endswith(("element/film.rs", "solver/assembly.rs")):
        return "film element kernel and law"
    if path.endswith(("solver/relax.rs", "core/src/rigid.rs", "solver/lbfgs.rs")):
        return "relaxation (kinetic damping, masses, residual, bodies)"
    if path.endswith("core/src/external.rs"):
        return "gravity and other external loads"
    return "other: " + path


_fns = {}


def enclosing_fn(path, line):
    """Name of the `fn` whose body holds `line` of the source file `path` (closures included)."""
    if path not in _fns:
        starts, names = [], []
        try:
            with open(path) as f:
                for i, text in enumerate(f, 1):
                    m = re.match(r"\s*(?:pub(?:\([a-z]+\))? )?fn (\w+)", text)
                    if m:
                        starts.append(i)
                        names.append(m.group(1))
        except OSError:
            pass
        _fns[path] = (starts, names)
    starts, names = _fns[path]
    k = bisect.bisect_right(starts, line) - 1
    return names[k] if k >= 0 else "?"


def main():
    data, binary = sys.argv[1], sys.argv[2]
    inside, outside = samples(data, binary)
    addrs = list(inside)
    total = sum(inside.values()) + sum(outside.values())
    stages, contact = collections.Counter(), collections.Counter()
    for a, chain in zip(addrs, inline_chains(binary, addrs)):
        ours = [(fn, loc) for fn, loc in chain if "/crates/" in loc]
        n = inside[a]
        if not ours:
            # A dependency's code (parry, rayon, std) called from a closure without line info:
            # by the dependency's file.
            loc = chain[0][1] if chain else "?"
            if any("parry" in l for _, l in chain):
                stages["contact stage"] += n
                contact["parry (BVH traversal, builds, refits)"] += n
            else:
                stages["other: " + loc.split(":")[0].rsplit("/", 2)[-1]] += n
            continue
        fn, loc = ours[0]
        file, _, ln = loc.partition(":")
        path = file.split("/crates/", 1)[1]
        m = re.match(r"\d+", ln)
        bar_loop = path.endswith("solver/assembly.rs") and in_bar_loop(file, int(m.group()) if m else 0)
        st = stage(path, fn, bar_loop)
        stages[st] += n
        if st == "contact stage":
            outer = [l for _, l in ours if "/crates/contact/" in l or "contact_stage.rs" in l][-1]
            p, _, ln = outer.partition(":")
            m = re.match(r"\d+", ln)
            contact[p.rsplit("/", 1)[-1] + ": " + enclosing_fn(p, int(m.group()) if m else 0)] += n
    for obj, n in outside.items():
        stages["outside the binary: " + obj] += n
    print(f"{total} samples")
    for k, n in stages.most_common():
        if 100 * n / total >= 0.05:
            print(f"{100 * n / total:6.2f}%  {k}")
    print("\ncontact stage by the entry function of crates/contact:")
    for k, n in contact.most_common(20):
        print(f"{100 * n / total:6.2f}%  {k}")


if __name__ == "__main__":
    main()
