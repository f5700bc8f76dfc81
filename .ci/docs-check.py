#!/usr/bin/env python3
"""Checks of the docs.rs-style build (run by .ci/docs-rs after it).

1. The crate READMEs are the crate docs (`#![doc = include_str!("../README.md")]`) and also the
   crates.io page, which knows no intra-doc links: every link in a README (outside code) must
   have a URL, a shortcut link like [`QTable`] through a reference definition at the README's end.
   Every docs.rs URL into one of our crates must name a page (and anchor) the build produced.
2. The `serde` derives behind `cfg_attr` carry docs.rs's "Available on crate feature serde only"
   badge (rustdoc does this since rust-lang/rust#159722; an older nightly would drop them).
Fails (exit 1) with what is wrong and what was expected.
"""

import json
import os
import re
import subprocess
import sys

# Crates whose README is not converted yet (their owner converts it; then remove it from here).
PENDING = set()
# Crates whose serde impls are all re-exported from the others.
REEXPORTS = {"somrl"}

failures = []


def prose(text):
    """The README without fenced code blocks and inline code spans outside links."""
    out, code = [], False
    for line in text.splitlines():
        if line.lstrip().startswith("```"):
            code = not code
            continue
        if not code:
            out.append(line)
    return "\n".join(out)


def check_readme(pkg, crate, doc):
    path = os.path.join(pkg["manifest_path"].rsplit("/", 1)[0], pkg.get("readme") or "README.md")
    text = prose(open(path, encoding="utf-8").read())
    defs = {}
    for m in re.finditer(r"^\[([^\]]+)\]:\s*(\S+)\s*$", text, re.M):
        defs[m.group(1).lower()] = m.group(2)
    body = re.sub(r"^\[([^\]]+)\]:\s*(\S+)\s*$", "", text, flags=re.M)
    urls = list(defs.values())
    for m in re.finditer(r"\[([^\]\n]+)\]\(([^)\s]+)\)", body):
        if not re.match(r"https?://", m.group(2)):
            failures.append(f"{path}: [{m.group(1)}]({m.group(2)}) is an intra-doc link; "
                            "crates.io shows it broken: expected a URL")
        urls.append(m.group(2))
    for m in re.finditer(r"\[(`[^`\]\n]+`)\](?![\[(])", body):
        if m.group(1).lower() not in defs:
            failures.append(f"{path}: [{m.group(1)}] has no reference definition; crates.io "
                            "shows it as brackets: expected a line "
                            f"[{m.group(1)}]: https://docs.rs/... at the end")
    ours = {p: c for p, c in CRATES.items()}
    for url in urls:
        m = re.match(r"https://docs\.rs/([^/]+)/latest/([^/#]+)/([^#]*)(?:#(.*))?$", url)
        if not m or m.group(1) not in ours:
            continue
        name, krate, page, frag = m.groups()
        if krate != ours[name]:
            failures.append(f"{path}: {url}: the crate of {name} is {ours[name]}, not {krate}")
            continue
        file = os.path.join(doc, krate, page or "index.html")
        if page.endswith("/") or page == "":
            file = os.path.join(doc, krate, page, "index.html")
        if not os.path.isfile(file):
            failures.append(f"{path}: {url}: the docs build has no page {file}")
            continue
        if frag and f'id="{frag}"' not in open(file, encoding="utf-8").read():
            failures.append(f"{path}: {url}: {file} has no anchor #{frag}")


def check_badges(pkg, crate, doc):
    if "serde" not in pkg["features"]:
        return
    badge = "Available on <strong>crate feature <code>serde</code></strong> only."
    derived, badged = 0, 0
    for root, _, files in os.walk(os.path.join(doc, crate)):
        for f in files:
            if not f.endswith(".html"):
                continue
            html = open(os.path.join(root, f), encoding="utf-8").read()
            # A type that exists only with the feature carries the badge once, at its top, and
            # rustdoc does not repeat it on its impls (their cfg is implied by the type's).
            head = re.split(r'<h2 id=', html, maxsplit=1)[0]
            if badge in head:
                continue
            for m in re.finditer(r'<section id="impl-(?:Serialize|Deserialize%3C\'de%3E)-for-[^"]*"'
                                 r'.*?</section>', html, re.S):
                # Only the impls this crate defines (the front door's re-exported types carry
                # their own crate's cfg, which rustdoc does not show across crates).
                if f"/src/{crate}/" not in m.group(0):
                    continue
                derived += 1
                badged += badge in m.group(0)
    if derived == 0 and pkg["name"] not in REEXPORTS:
        failures.append(f"{crate}: no Serialize/Deserialize impl in the docs; expected the serde "
                        "feature's impls (was the build run with --all-features?)")
    elif derived == 0:
        print(f"docs-check: {crate}: re-exports only, no serde impl of its own")
    elif badged < derived and os.environ.get("SOMRL_DOCS_NO_DERIVE_BADGES"):
        print(f"docs-check: {crate}: {badged} of {derived} serde impls badged (derive badges not "
              "checked: this nightly predates rust-lang/rust#159722)", flush=True)
    elif badged < derived:
        failures.append(f"{crate}: {derived - badged} of {derived} Serialize/Deserialize impls "
                        "lack the 'crate feature serde' badge; expected all (a nightly after "
                        "2026-07-22 badges cfg_attr derives)")
    else:
        print(f"docs-check: {crate}: {badged} serde impls badged", flush=True)


meta = json.loads(subprocess.run(["cargo", "metadata", "--format-version", "1", "--locked",
                                  "--no-deps"], check=True, capture_output=True,
                                 text=True).stdout)
doc = os.path.join(meta["target_directory"], "doc")
members = [p for p in meta["packages"] if p.get("publish") != []]
CRATES = {p["name"]: p["name"].replace("-", "_") for p in members}
for pkg in members:
    crate = CRATES[pkg["name"]]
    if pkg["name"] not in PENDING:
        check_readme(pkg, crate, doc)
    check_badges(pkg, crate, doc)

if failures:
    print("docs-check: FAILED", file=sys.stderr)
    for f in failures:
        print("  " + f, file=sys.stderr)
    sys.exit(1)
print(f"docs-check: the READMEs of {len(CRATES) - len(PENDING)} crates link by URL only, and "
      "every docs.rs URL names a page of the build")
