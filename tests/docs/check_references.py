#!/usr/bin/env python3
"""Every project path named in a doc or a comment exists, and every Markdown link resolves.

Scans the project's text files (sources, headers, CMake, scripts, Markdown,
TOML) for words that look like a path inside the project -- a top-level
folder of the project followed by at least one more part, such as
sim_server/app/flight_node.hpp or docs/cfd.md -- and fails naming each one
that is neither a file nor a folder. Paths under build/ or runs/ (outputs),
with wildcards or placeholders (<name>, *, {a,b}) are outputs or patterns,
not references, and are skipped.

usage: check_references.py [ROOT]
"""
import os
import re
import sys

ROOT = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", ".."))
TOP = ["sim_server", "cfd_cluster", "cockpit_bridge", "idl", "net", "monitor", "tests", "deploy", "data",
       "scenarios", "docs", "bench", "common", "cmake"]
EXTS = (".cpp", ".hpp", ".h", ".c", ".in", ".txt", ".cmake", ".sh", ".py", ".md", ".toml", ".xml", ".json", ".idl")
SKIP_DIRS = {".git", "build", "runs", "node_modules", "__pycache__", "vendor"}
# A path: a top-level folder, then parts of letters, digits, _ . - separated by /.
PATH = re.compile(r"(?<![\w./-])(?:\.\./)*(?:" + "|".join(TOP) + r")(?:/[A-Za-z0-9_.+-]+)+/?")


def candidates(text):
    for m in PATH.finditer(text):
        p = m.group(0).rstrip(".,:;)'\"`/")
        while p.startswith("../"):
            p = p[3:]
        tail = text[m.end():m.end() + 1]
        if tail in ("*", "<", "{", "$") or "<" in p:
            continue  # a pattern or a placeholder
        yield p


def executables():
    """Names of the project's executables (a doc may name one by the folder it is built in)."""
    names = set()
    for d, dirs, files in os.walk(ROOT):
        dirs[:] = [x for x in dirs if x not in SKIP_DIRS and not x.startswith("build")]
        if "CMakeLists.txt" in files:
            text = open(os.path.join(d, "CMakeLists.txt"), encoding="utf-8").read()
            names.update(re.findall(r"add_executable\(\s*([A-Za-z0-9_.+-]+)", text))
    return names


def exists(p, exes):
    full = os.path.join(ROOT, p)
    if os.path.exists(full):
        return True
    base = os.path.basename(p)
    if "." not in base:
        # A module named without its extension (cfd_cluster/io/airwake_hdf5), or an executable by
        # the folder it is built in (sim_server/tools/pilcfd-pitch-budget).
        if any(os.path.exists(full + e) for e in (".hpp", ".cpp", ".h", ".py", ".sh")):
            return True
        if base in exes:
            return True
    return False


def main():
    exes = executables()
    missing = []
    scanned = 0
    for d, dirs, files in os.walk(ROOT):
        dirs[:] = [x for x in dirs if x not in SKIP_DIRS and not x.startswith("build")]
        for f in files:
            if not f.endswith(EXTS) and f not in ("CMakeLists.txt", "run"):
                continue
            path = os.path.join(d, f)
            rel = os.path.relpath(path, ROOT)
            if rel.startswith("tests/docs/") or rel.startswith("tests/regression/reference/"):
                continue
            try:
                text = open(path, encoding="utf-8").read()
            except (UnicodeDecodeError, OSError):
                continue
            scanned += 1
            if f.endswith(".md"):
                # Markdown links are relative to the page.
                for n, line in enumerate(text.splitlines(), 1):
                    for target in re.findall(r"\]\(([^)\s]+)\)", line):
                        if re.match(r"[a-z]+:", target) or target.startswith("#"):
                            continue
                        t = target.split("#")[0]
                        if t and not os.path.exists(os.path.normpath(os.path.join(d, t))):
                            missing.append(f"{rel}:{n}: links to {target}, which the project does not have")
            for n, line in enumerate(text.splitlines(), 1):
                for p in candidates(line):
                    if p.startswith(("build/", "runs/")) or "/build/" in p or "/runs/" in p:
                        continue
                    if p.count("/") < 2 and "." not in os.path.basename(p):
                        continue  # "net/raw", "sim/bridge": words with a slash, not a path
                    if not exists(p, exes):
                        missing.append(f"{rel}:{n}: names {p}, which the project does not have")
    for m in missing:
        print(m)
    print(f"check_references: {scanned} files scanned, {len(missing)} missing path(s)")
    return 1 if missing else 0


if __name__ == "__main__":
    sys.exit(main())
