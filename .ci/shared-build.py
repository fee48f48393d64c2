#!/usr/bin/env python3
"""Compares the units of cargo builds, from their `--message-format=json` output.

    .ci/shared-build.py FIRST.jsonl SECOND.jsonl [THIRD.jsonl ...]
    .ci/shared-build.py --no-others TARGET/release FIRST.jsonl [SECOND.jsonl ...]

Each later build must reuse every unit an earlier one built: a crate (library, proc-macro,
build script, binary) that two builds both compile must have the same file names, that is the
same unit hash (features, profile, flags), in both, and be fresh in the later one (run right
after the earlier: nothing rebuilt in place either). Units of test targets (profile.test) and
examples are a build's own and are not compared. A unit that is compiled twice is printed
with the features of each build; the fix is to add the union of those features to
crates/goalrl-hack/Cargo.toml (the workspace-hack crate that every workspace crate depends
on), in [dependencies] or, for proc-macros and build scripts' dependencies, in
[build-dependencies].

With --no-others, the profile folder (target/release) must hold no other compiled unit of the
crates that the builds compiled than theirs: no other `deps/lib<crate>-<hash>.rlib` or `.so`,
no other `build/<package>-<hash>/`. Run after a build whose JSON messages cannot be had (maturin
runs cargo itself), in a target/ that started empty, this tells whether that build compiled any
of those crates again under another hash. (Units of checks, .rmeta only, are not looked at.)

Prints one line per build (units compiled, fresh, reused) and exits 1 on any failure.
"""
import json
import re
import sys
from pathlib import Path


def units(path, with_sources=False):
    """(package_id, target name, kinds, test) -> (filenames or out_dir, features, fresh)."""
    found = {}
    sources = {}
    with open(path, encoding="utf-8") as f:
        for line in f:
            line = line.strip()
            if not line.startswith("{"):
                continue
            msg = json.loads(line)
            reason = msg.get("reason")
            if reason == "compiler-artifact":
                t = msg["target"]
                key = (msg["package_id"], t["name"], tuple(t["kind"]), msg["profile"]["test"])
                files = tuple(sorted(msg["filenames"]))
                found[key] = (files, tuple(msg["features"]), msg["fresh"])
                sources[key] = t["src_path"]
            elif reason == "build-script-executed":
                key = (msg["package_id"], "build-script-run", ("run",), False)
                found[key] = ((msg["out_dir"],), (), None)
    if with_sources:
        return found, sources
    return found


def short(package_id):
    # "registry+https://...#serde@1.0.230" or "path+file:///.../goalrl-sim#0.1.0"
    tail = package_id.rsplit("/", 1)[-1]
    name, _, version = tail.partition("#")
    return version if "@" in version else f"{name}@{version}"


def own(key):
    """Units that belong to one build only: tests, benches, examples."""
    _, _, kinds, test = key
    return test or "example" in kinds or "bench" in kinds or "test" in kinds


def no_others(profile_dir, paths):
    allowed = set()
    libs = {}  # crate name -> source files of its units (lib<name>-<hash>.rlib / .so)
    scripts = {}  # package name -> build scripts' source files (build/<package>-<hash>/)
    for path in paths:
        found, sources = units(path, with_sources=True)
        for key, (files, _, _) in found.items():
            allowed.update(Path(f).name for f in files)
            allowed.update(Path(f).parent.name for f in files if "/build/" in f)
            if key[2] == ("run",) or own(key):
                continue
            if "custom-build" in key[2]:
                scripts.setdefault(short(key[0]).rsplit("@", 1)[0], set()).add(sources[key])
            else:
                libs.setdefault(key[1].replace("-", "_"), set()).add(sources[key])

    def same_crate(dep_info, srcs):
        # The unit's dep-info names its sources: the same crate (and version) as one built before?
        try:
            text = dep_info.read_text(encoding="utf-8", errors="replace")
        except OSError:
            return True
        return any(src in text for src in srcs)

    others = []
    hexhash = "[0-9a-f]{16}"
    for f in sorted((profile_dir / "deps").iterdir()):
        m = re.fullmatch(rf"lib(.+)-({hexhash})\.(rlib|so)", f.name)
        if m and m.group(1) in libs and f.name not in allowed:
            if same_crate(f.with_name(f"{m.group(1)}-{m.group(2)}.d"), libs[m.group(1)]):
                others.append(f"deps/{f.name}")
    for d in sorted((profile_dir / "build").iterdir()):
        m = re.fullmatch(rf"(.+)-{hexhash}", d.name)
        if m and m.group(1) in scripts and d.name not in allowed:
            for dep_info in d.glob("build_script_build-*.d"):
                if same_crate(dep_info, scripts[m.group(1)]):
                    others.append(f"build/{d.name}/")
    for o in others:
        print(f"  another unit of a crate built before: {profile_dir}/{o}")
    print(f"{profile_dir}: the {len(libs)} crates and {len(scripts)} build scripts of"
          f" {', '.join(paths)} looked for, {len(others)} other units of them (expected none)")
    return 1 if others else 0


def main(argv):
    if len(argv) >= 4 and argv[1] == "--no-others":
        return no_others(Path(argv[2]), argv[3:])
    if len(argv) < 3:
        print(__doc__, file=sys.stderr)
        return 2
    failed = False
    seen = {}  # key -> (files, features, build path)
    for path in argv[1:]:
        build = units(path)
        compiled = sum(1 for v in build.values() if v[2] is False)
        reused = twice = 0
        for key, (files, features, fresh) in sorted(build.items()):
            if key in seen:
                # Same file names (for binaries, which cargo copies to target/release/NAME, also
                # fresh): the same unit, reused.
                if seen[key][0] == files and fresh is not False:
                    reused += 1
                elif not own(key):
                    twice += 1
                    failed = True
                    print(
                        f"  compiled again: {short(key[0])} {key[1]} ({', '.join(key[2])}):"
                        f" features [{','.join(seen[key][1])}] in {seen[key][2]},"
                        f" [{','.join(features)}] in {path}"
                    )
        for key, (files, features, _) in build.items():
            seen.setdefault(key, (files, features, path))
        print(f"{path}: {len(build)} units, {compiled} compiled, {reused} shared with the"
              f" builds before it, {twice} compiled again")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
