#!/usr/bin/env python3
"""Maintenance tool (not a CI gate): give a crate README's intra-doc links URLs, so that they
work on crates.io as well as on docs.rs. Run after a docs build of the crates
(`.ci/docs-rs`, or `cargo doc --no-deps --all-features -p ...`):

    python3 .ci/readme-links.py PACKAGE...

For each package it reads where rustdoc resolved each link of the README (the crate page's HTML)
and rewrites the README: inline intra-doc links `[text](path)` get the docs.rs URL, shortcut
links like [`QTable`] keep their text and get a reference definition at the end
(`[`QTable`]: https://docs.rs/qlearn/latest/qlearn/struct.QTable.html`), which rustdoc uses too.
Run it once per README (a second run would add a second block of definitions);
`.ci/docs-check.py` then checks that every URL names a page of the build.
"""
import html
import json
import os
import posixpath
import re
import subprocess
import sys

META = json.loads(subprocess.run(["cargo", "metadata", "--format-version", "1", "--locked",
                                  "--no-deps"], check=True, capture_output=True, text=True).stdout)
DOC = os.path.join(META["target_directory"], "doc")
PKG = {p["name"].replace("-", "_"): p["name"] for p in META["packages"]}
DIRS = {p["name"]: os.path.dirname(p["manifest_path"]) for p in META["packages"]}
def to_url(crate, href):
    if href.startswith("http"):
        return href.replace("doc.rust-lang.org/nightly/", "doc.rust-lang.org/stable/")
    p = posixpath.normpath(posixpath.join(crate, href))
    top = p.split("/")[0]
    return f"https://docs.rs/{PKG[top]}/latest/{p}"
def anchors(crate):
    s = open(f"{DOC}/{crate}/index.html").read()
    i = s.index('class="docblock"'); j = s.index('</details>', i)
    out = {}
    for h, t in re.findall(r'<a href="([^"]*)"[^>]*>(.*?)</a>', s[i:j]):
        out.setdefault(html.unescape(re.sub('<[^>]+>', '', t)), set()).add(to_url(crate, h))
    return out
def split_code(text):
    # (is_code, chunk) pieces: fenced blocks are code.
    parts, cur, code = [], [], False
    for line in text.splitlines(keepends=True):
        if line.lstrip().startswith("```"):
            if not code:
                parts.append((False, "".join(cur))); cur = [line]; code = True
            else:
                cur.append(line); parts.append((True, "".join(cur))); cur = []; code = False
            continue
        cur.append(line)
    parts.append((code, "".join(cur)))
    return parts
for package in sys.argv[1:]:
    crate = package.replace("-", "_")
    path = os.path.join(DIRS[package], "README.md")
    text = open(path).read()
    a = anchors(crate)
    defs = {}
    def inline(m):
        label, target = m.group(1), m.group(2)
        if target.startswith("http"):
            return f"[{label}]({target})"
        key = label.strip("`")
        urls = a[key]; assert len(urls) == 1, (key, urls)
        return f"[{label}]({next(iter(urls))})"
    existing = {m.group(1).lower() for m in
                re.finditer(r"^\[(`[^`\]\n]+`)\]:\s*\S+\s*$", text, re.M)}

    def shortcut(m):
        key = m.group(1)
        if f"`{key}`".lower() in existing:  # already has a definition (or is one)
            return m.group(0)
        urls = a.get(key)
        assert urls and len(urls) == 1, (crate, key, urls)
        defs[f"[`{key}`]"] = next(iter(urls))
        return m.group(0)
    out = []
    for code, chunk in split_code(text):
        if not code:
            chunk = re.sub(r"\[([^\]\n]+)\]\(([^)\s]+)\)", inline, chunk)
            chunk = re.sub(r"\[`([^`\]\n]+)`\](?![\[(])", shortcut, chunk)
        out.append(chunk)
    text = "".join(out).rstrip("\n") + "\n"
    marker = "<!-- Link targets"
    if defs and marker in text:
        text += "".join(f"{k}: {v}\n" for k, v in defs.items())
    elif defs:
        text += "\n<!-- Link targets, so that the links work on crates.io too (docs.rs resolves them the same way). -->\n\n"
        text += "".join(f"{k}: {v}\n" for k, v in defs.items())
    open(path, "w").write(text)
    print(crate, len(defs))
