#!/usr/bin/env python3
"""What crates.io checks on upload and `cargo publish --dry-run` does not, for every publishable
crate: at most 5 keywords, each at most 20 characters of ASCII letters, digits, `-` or `_`
starting with a letter; at most 5 categories, each a crates.io category slug; a description, a
licence and a readme. Fails (exit 1) with what is wrong and what was expected."""

import json
import re
import subprocess
import sys

# crates.io category slugs in use (https://crates.io/category_slugs). Add a slug here only after
# checking it on that page: an unknown slug makes the upload fail.
CATEGORIES = {
    "algorithms", "mathematics", "science", "science::robotics", "simulation",
    "visualization",  # som-plot; the slug of crates.io's "Visualization" category
}

meta = json.loads(subprocess.run(
    ["cargo", "metadata", "--format-version", "1", "--locked", "--no-deps"],
    check=True, capture_output=True, text=True).stdout)
failures = []
crates = [p for p in meta["packages"] if p.get("publish") != []]
for p in crates:
    n = p["name"]
    kw = p.get("keywords") or []
    if not kw or len(kw) > 5:
        failures.append(f"{n}: {len(kw)} keywords, expected 1 to 5")
    for k in kw:
        if len(k) > 20 or not re.fullmatch(r"[A-Za-z][A-Za-z0-9_-]*", k):
            failures.append(f"{n}: keyword {k!r}: expected at most 20 characters of ASCII "
                            "letters, digits, - or _, starting with a letter")
    cats = p.get("categories") or []
    if not cats or len(cats) > 5:
        failures.append(f"{n}: {len(cats)} categories, expected 1 to 5")
    for c in cats:
        if c not in CATEGORIES:
            failures.append(f"{n}: category {c!r} is not one of {sorted(CATEGORIES)}")
    for field in ("description", "license", "readme", "rust_version"):
        if not p.get(field):
            failures.append(f"{n}: no {field}")
    docsrs = (p.get("metadata") or {}).get("docs", {}).get("rs", {})
    if docsrs.get("all-features") is not True or docsrs.get("rustdoc-args") != ["--cfg", "docsrs"]:
        failures.append(f"{n}: [package.metadata.docs.rs] is {docsrs}, expected all-features = "
                        "true and rustdoc-args = [\"--cfg\", \"docsrs\"]")
if failures:
    print("manifests: FAILED", file=sys.stderr)
    for f in failures:
        print("  " + f, file=sys.stderr)
    sys.exit(1)
print(f"manifests: {len(crates)} crates: keywords, categories, description, licence, readme, "
      "docs.rs metadata as crates.io and docs.rs expect")
