#!/usr/bin/env python3
"""Every reference in the code and the documents resolves inside the repository.

Checked in every source, build, configuration and document file (the fuzz
corpus excepted: it is mutated data):
  - no relative path climbs out of the repository (a `../x` that, from the
    file's folder, resolves above the repository's root);
  - every repository path written in backticks or as a Markdown link
    (`common/estimation/rls.h`, [dds](dds.md)) exists;
  - `docs/equations.md section N` names a section that exists, and
    `docs/architecture.md rule N` a rule that exists;
  - a bare document name in capitals (a .md file) that is not a file beside the
    citing file is an error.
Usage: check_references.py REPO_ROOT
"""

import os
import re
import sys

ROOTS = ("common/", "services/", "tools/", "deploy/", "idl/", "tests/", "cmake/", "docs/", ".ci/")
SKIP_DIRS = {".git", "build", "out", "node_modules"}
SKIP_PREFIXES = ("tests/fuzz/corpus/",)
TEXT_SUFFIXES = (".h", ".cpp", ".cc", ".proto", ".idl", ".txt", ".cmake", ".md", ".xml", ".sh", ".py",
                 ".service", ".default", ".json")
SCRIPT_FOLDERS = ("tools/", ".ci/")  # scripts without a suffix


def files(root):
    for directory, dirs, names in os.walk(root):
        dirs[:] = [d for d in dirs if d not in SKIP_DIRS]
        for name in names:
            path = os.path.relpath(os.path.join(directory, name), root)
            if path.startswith(SKIP_PREFIXES):
                continue
            if name.endswith(TEXT_SUFFIXES) or ("." not in name and path.startswith(SCRIPT_FOLDERS)):
                yield path


def read(root, path):
    try:
        with open(os.path.join(root, path), encoding="utf-8") as f:
            return f.read()
    except (UnicodeDecodeError, OSError):
        return None


def numbered(text, pattern):
    return {int(m.group(1)) for m in re.finditer(pattern, text, re.MULTILINE)}


def main():
    root = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else ".")
    equations = read(root, "docs/equations.md") or ""
    architecture = read(root, "docs/architecture.md") or ""
    sections = numbered(equations, r"^## (\d+)\.")
    rules = numbered(architecture, r"^(\d+)\. \*\*")
    problems = []
    checked = 0
    for path in sorted(files(root)):
        text = read(root, path)
        if text is None:
            continue
        here = os.path.dirname(path)
        for number, line in enumerate(text.splitlines(), 1):
            where = f"{path}:{number}"
            for m in re.finditer(r"(?<![\w./])((?:\.\./)+[\w.-][\w./-]*)", line):
                target = os.path.normpath(os.path.join(root, here, m.group(1)))
                if os.path.commonpath([root, target]) != root:
                    problems.append(f"{where}: {m.group(1)} points outside the repository")
            for m in re.finditer(r"\b([A-Z][A-Z-]+\.md)\b", line):
                name = m.group(1)
                if name not in ("README.md",) and not os.path.exists(os.path.join(root, here, name)):
                    problems.append(f"{where}: {name} is not a file of the repository")
            for m in re.finditer(r"docs/equations\.md,? section (\d+)", line):
                checked += 1
                if int(m.group(1)) not in sections:
                    problems.append(f"{where}: docs/equations.md has no section {m.group(1)}")
            for m in re.finditer(r"docs/architecture\.md,? rules? (\d+)", line):
                checked += 1
                if int(m.group(1)) not in rules:
                    problems.append(f"{where}: docs/architecture.md has no rule {m.group(1)}")
            candidates = [m.group(1) for m in re.finditer(r"`([^`\s]+)`", line)]
            if path.endswith(".md"):
                candidates += [m.group(1) for m in re.finditer(r"\]\(([^)\s#]+)(?:#[^)]*)?\)", line)]
            for candidate in candidates:
                target = candidate.rstrip(".,:;")
                if "://" in target or any(c in target for c in "*$<>{}|") or "..." in target:
                    continue
                target = re.sub(r":\d+(-\d+)?$", "", target)  # file.cpp:42
                if target.startswith(ROOTS):
                    full = os.path.join(root, target)
                elif path.endswith(".md") and target.endswith(".md") and "/" not in target:
                    full = os.path.join(root, here, target)
                elif path.endswith(".md") and target.startswith("../"):
                    full = os.path.normpath(os.path.join(root, here, target))
                else:
                    continue
                checked += 1
                if not os.path.exists(full):
                    problems.append(f"{where}: {candidate} does not exist")
    for problem in problems:
        print(problem)
    print(f"{checked} references checked, {len(problems)} unresolved")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
