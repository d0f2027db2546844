#!/usr/bin/env python3
"""Check every Markdown link and image of the repository's documentation.

    tools/check_links.py [--root DIR] [FILE.md ...]

Without files it checks README.md and docs/*.md under the root (default: the
repository this script is in). For each inline link or image
`[text](target)` / `![alt](target)`, reference definition `[id]: target`,
HTML `href="..."` / `src="..."` and autolink `<http://...>` outside code:

- a relative target must exist inside the root; a `#anchor` (alone, or after
  a Markdown file) must be the GitHub-style slug of one of that file's
  headings;
- no target may leave the root: `../` past it, an absolute path
  (`/work/...`), or a path through the sibling `shared` folder;
- an http(s) target is refused unless it is in ALLOWED_URLS (empty: the
  documentation links only to itself).

Text anywhere in the file, code included, that names `../shared/` or
`/work/` is refused too: such a path means nothing in a clone.

Prints one line per problem, `FILE:LINE: message`, and exits 1 if there was
any, 0 otherwise. Python standard library only.
"""

import argparse
import os
import re
import sys
import unicodedata
from pathlib import Path

# http(s) targets the documentation may link to. Empty on purpose.
ALLOWED_URLS = frozenset()

# Paths that exist only on the machine the project was developed on.
OUTSIDE_TEXT = re.compile(r"\.\./shared/|(?<![\w.])/work/")

FENCE = re.compile(r"^\s{0,3}(`{3,}|~{3,})")
HEADING = re.compile(r"^\s{0,3}(#{1,6})\s+(.*?)\s*#*\s*$")
INLINE_LINK = re.compile(r"!?\[(?:[^\[\]]|\[[^\[\]]*\])*\]\(\s*<?([^)\s>]*)>?(?:\s+[\"'(][^)]*)?\)")
REFERENCE_DEF = re.compile(r"^\s{0,3}\[[^\]]+\]:\s*<?(\S+?)>?(?:\s+.*)?$")
HTML_ATTR = re.compile(r"""\b(?:href|src)\s*=\s*["']([^"']*)["']""", re.IGNORECASE)
AUTOLINK = re.compile(r"<(https?://[^>\s]+)>")
BARE_URL = re.compile(r"(?<![(<\w])(https?://[^\s)>\]]+)")
CODE_SPAN = re.compile(r"(`+)(.+?)\1")


def github_slug(text):
    """The anchor GitHub gives a heading: rendered text, lower case, every
    character but letters, digits, '_', '-' and ' ' dropped, spaces to '-'."""
    text = re.sub(r"!?\[([^\]]*)\]\([^)]*\)", r"\1", text)  # links: their text
    text = re.sub(r"<[^>]+>", "", text)                       # inline HTML
    text = text.replace("`", "").replace("*", "")
    text = re.sub(r"(?<!\w)_+|_+(?!\w)", "", text)              # _emphasis_
    out = []
    for ch in text.lower():
        cat = unicodedata.category(ch)
        if ch in "-_ " or cat[0] in "LN" or cat == "Mn":
            out.append("-" if ch == " " else ch)
    return "".join(out)


def strip_code_spans(line):
    return CODE_SPAN.sub(lambda m: " " * len(m.group(0)), line)


def prose_lines(text):
    """(line number, line) of the lines outside fenced code blocks."""
    fence = None
    for number, line in enumerate(text.splitlines(), start=1):
        m = FENCE.match(line)
        if m:
            marker = m.group(1)
            if fence is None:
                fence = marker[0] * len(marker)
            elif marker.startswith(fence):
                fence = None
            continue
        if fence is None and not line.startswith("    "):
            yield number, line


def anchors_of(path, cache):
    if path not in cache:
        seen = {}
        anchors = set()
        text = path.read_text(encoding="utf-8")
        for _, line in prose_lines(text):
            m = HEADING.match(line)
            if not m:
                continue
            slug = github_slug(m.group(2))
            count = seen.get(slug, 0)
            seen[slug] = count + 1
            anchors.add(slug if count == 0 else f"{slug}-{count}")
        for m in re.finditer(r"""<a\s+(?:name|id)\s*=\s*["']([^"']+)["']""", text):
            anchors.add(m.group(1))
        cache[path] = anchors
    return cache[path]


def targets(text):
    """(line number, target) of every link outside code."""
    for number, line in prose_lines(text):
        line = strip_code_spans(line)
        found = [m.group(1) for m in INLINE_LINK.finditer(line)]
        m = REFERENCE_DEF.match(line)
        if m:
            found.append(m.group(1))
        found += [m.group(1) for m in HTML_ATTR.finditer(line)]
        found += [m.group(1) for m in AUTOLINK.finditer(line)]
        without_links = AUTOLINK.sub("", INLINE_LINK.sub("", line))
        found += [m.group(1) for m in BARE_URL.finditer(without_links)]
        for target in found:
            yield number, target


def check_target(source, target, root, cache):
    """The problem with one link target, or None."""
    if re.match(r"https?://", target, re.IGNORECASE):
        if target in ALLOWED_URLS:
            return None
        return f"external link {target} (not in ALLOWED_URLS of tools/check_links.py)"
    if re.match(r"[a-z][a-z0-9+.-]*:", target, re.IGNORECASE):
        return f"link with scheme {target.split(':')[0]}: {target}"
    path_part, _, anchor = target.partition("#")
    if path_part.startswith("/"):
        return f"absolute path {target} leaves the repository"
    if path_part:
        resolved = Path(os.path.normpath(source.parent / path_part))
        try:
            resolved.relative_to(root)
        except ValueError:
            return f"{target} leaves the repository"
        if "shared" in Path(path_part).parts and not resolved.exists():
            return f"{target} points at the shared folder outside the repository"
        if not resolved.exists():
            return f"{target}: no such file in the repository"
    else:
        resolved = source
    if anchor:
        if resolved.is_dir() or resolved.suffix.lower() != ".md":
            return f"{target}: anchor on a file that is not Markdown"
        if anchor not in anchors_of(resolved, cache):
            return f"{target}: no heading with anchor #{anchor} in {resolved.relative_to(root)}"
    return None


def check_file(path, root, cache):
    problems = []
    text = path.read_text(encoding="utf-8")
    shown = path.relative_to(root) if path.is_relative_to(root) else path
    for number, line in enumerate(text.splitlines(), start=1):
        for m in OUTSIDE_TEXT.finditer(line):
            problems.append((number, f"names {m.group(0)}..., a path outside the repository"))
    for number, target in targets(text):
        problem = check_target(path, target, root, cache)
        if problem:
            problems.append((number, problem))
    return [f"{shown}:{number}: {problem}" for number, problem in sorted(problems)]


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--root", type=Path, default=Path(__file__).resolve().parent.parent,
                        help="repository root (default: the one holding this script)")
    parser.add_argument("files", nargs="*", type=Path,
                        help="Markdown files (default: README.md and docs/*.md)")
    args = parser.parse_args(argv)
    root = args.root.resolve()
    files = [f.resolve() for f in args.files] or \
        [root / "README.md"] + sorted((root / "docs").glob("*.md"))
    cache = {}
    problems = []
    for f in files:
        if not f.is_file():
            problems.append(f"{f}: no such Markdown file")
            continue
        problems += check_file(f, root, cache)
    for p in problems:
        print(p)
    print(f"check_links: {len(files)} file(s), {len(problems)} problem(s)")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
