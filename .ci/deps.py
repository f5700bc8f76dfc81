#!/usr/bin/env python3
"""Licence and duplicate-version check of what the published crates bring to a user.

For each publishable crate (every workspace member without `publish = false`), the normal and
build dependencies that cargo actually activates (`cargo tree`, all features, every target
platform) must be licensed under the allow-list below, and no crate may appear in two versions,
except the documented second rand family that linfa brings into qlearn-svm (and into somrl with
its `svm` feature). Dev-dependencies are not checked: they are never built by a user.

The package list and each package's `license` field come from `cargo metadata --locked`; the set
of packages each crate really builds comes from `cargo tree` (cargo metadata's resolve also lists
optional dependencies that no feature turns on, e.g. nalgebra's glam conversions).
Fails (exit 1) with what is wrong and what was expected.
"""

import json
import re
import subprocess
import sys

# SPDX identifiers a dependency may be used under. MPL-2.0 is not in the tree; add it here with a
# note if a dependency needs it.
ALLOWED = {
    "MIT", "Apache-2.0", "BSD-2-Clause", "BSD-3-Clause", "ISC", "Zlib",
    "Unicode-3.0", "Unicode-DFS-2016", "CC0-1.0",
}
# Exceptions that do not narrow a licence's permissions.
ALLOWED_EXCEPTIONS = {"LLVM-exception"}

# The second versions that qlearn-svm's solver (linfa 0.8) brings: rand 0.8 with rand_core 0.6
# and getrandom 0.2, and thiserror 1 (kdtree, through linfa-nn) with syn 2 (thiserror-impl 1,
# zerocopy-derive through rand_chacha 0.3). See qlearn-svm's README.
SVM_DUPLICATES = {"rand", "rand_core", "getrandom", "thiserror", "thiserror-impl", "syn"}
# (crate, features) whose dependency tree includes qlearn-svm.
WITH_SVM = {"qlearn-svm", "somrl"}


def run(*args):
    out = subprocess.run(args, check=True, capture_output=True, text=True)
    return out.stdout


def allowed(expr):
    """Whether an SPDX expression (with `/` as the old `OR`) allows use under ALLOWED."""
    tokens = re.findall(r"\(|\)|[^\s()]+", expr.replace("/", " OR "))
    pos = 0

    def peek():
        return tokens[pos] if pos < len(tokens) else None

    def take():
        nonlocal pos
        pos += 1
        return tokens[pos - 1]

    def primary():
        if peek() == "(":
            take()
            v = disjunction()
            if take() != ")":
                raise ValueError(f"unbalanced parentheses in {expr!r}")
            return v
        ident = take()
        ok = ident in ALLOWED
        if peek() == "WITH":
            take()
            ok = ok and take() in ALLOWED_EXCEPTIONS
        return ok

    def conjunction():
        v = primary()
        while peek() == "AND":
            take()
            v = primary() and v
        return v

    def disjunction():
        v = conjunction()
        while peek() == "OR":
            take()
            v = conjunction() or v
        return v

    v = disjunction()
    if pos != len(tokens):
        raise ValueError(f"cannot read the licence expression {expr!r}")
    return v


def main():
    meta = json.loads(run("cargo", "metadata", "--format-version", "1", "--locked"))
    packages = {(p["name"], p["version"]): p for p in meta["packages"]}
    members = [p for p in meta["packages"] if p["id"] in set(meta["workspace_members"])]
    publishable = sorted(p["name"] for p in members if p.get("publish") != [])
    if not publishable:
        sys.exit("deps: no publishable crate found")

    failures = []
    checked = set()

    def tree(crate, features):
        lines = run(
            "cargo", "tree", "--locked", "-p", crate, "-e", "normal,build", "--target", "all",
            "--prefix", "none", "--format", "{p}", *features,
        ).splitlines()
        found = set()
        for line in lines:
            m = re.match(r"(\S+) v(\S+)", line)
            if m:
                found.add((m.group(1), m.group(2)))
        return found

    def check(crate, features, label):
        found = tree(crate, features)
        for name, version in sorted(found):
            pkg = packages.get((name, version))
            if pkg is None:
                failures.append(f"{label}: {name} {version} is not in cargo metadata")
                continue
            lic = pkg.get("license")
            if not lic:
                failures.append(
                    f"{label}: {name} {version} has no SPDX licence (license_file: "
                    f"{pkg.get('license_file')}); expected one of {sorted(ALLOWED)}"
                )
            else:
                try:
                    ok = allowed(lic)
                except ValueError as e:
                    ok = False
                    lic = f"{lic} ({e})"
                if not ok:
                    failures.append(
                        f"{label}: {name} {version} is licensed {lic}, expected an expression "
                        f"allowing one of {sorted(ALLOWED)}"
                    )
            checked.add((name, version))
        versions = {}
        for name, version in found:
            versions.setdefault(name, []).append(version)
        allowed_dups = SVM_DUPLICATES if crate in WITH_SVM and "--all-features" in features else set()
        for name, vs in sorted(versions.items()):
            if len(vs) > 1 and name not in allowed_dups:
                failures.append(
                    f"{label}: {name} in {len(vs)} versions ({', '.join(sorted(vs))}); expected one "
                    "(only qlearn-svm's rand 0.8 family may repeat: "
                    f"{', '.join(sorted(SVM_DUPLICATES))})"
                )

    for crate in publishable:
        check(crate, ["--all-features"], f"{crate} (all features)")
    # somrl without `svm` must have no second version at all.
    if "somrl" in publishable:
        somrl = next(p for p in members if p["name"] == "somrl")
        rest = sorted(f for f in somrl["features"] if f not in ("default", "svm"))
        check("somrl", ["--features", ",".join(rest)] if rest else [], "somrl (without svm)")

    if failures:
        print("deps: FAILED", file=sys.stderr)
        for f in failures:
            print("  " + f, file=sys.stderr)
        sys.exit(1)
    print(
        f"deps: {len(checked)} packages in the trees of {len(publishable)} crates "
        f"({', '.join(publishable)}): licences allowed, no duplicate versions outside "
        "qlearn-svm's rand 0.8 family"
    )


if __name__ == "__main__":
    main()
