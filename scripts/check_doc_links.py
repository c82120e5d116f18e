#!/usr/bin/env python3
"""Checks that every relative link in the project's Markdown pages resolves: the file exists and,
for a link with #anchor, the target page has a heading with that anchor (GitHub's rule: lower
case, punctuation dropped, spaces as hyphens, repeats numbered). Prints each broken link and exits
1 if there is one.

    python3 scripts/check_doc_links.py [REPOSITORY_ROOT]
"""
import pathlib
import re
import sys

LINK = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)\)")
HEADING = re.compile(r"^(#{1,6})\s+(.*?)\s*#*\s*$")
FENCE = re.compile(r"```.*?```", re.S)


def anchors(page: pathlib.Path) -> set:
    found, seen, in_fence = set(), {}, False
    for line in page.read_text(encoding="utf-8").splitlines():
        if line.startswith("```"):
            in_fence = not in_fence
            continue
        m = None if in_fence else HEADING.match(line)
        if not m:
            continue
        slug = re.sub(r"[^\w\- ]", "", m.group(2).replace("`", "").replace("*", "").lower())
        slug = slug.replace(" ", "-")
        if slug in seen:
            seen[slug] += 1
            slug = f"{slug}-{seen[slug]}"
        else:
            seen[slug] = 0
        found.add(slug)
    return found


def main() -> int:
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".").resolve()
    pages = [root / "README.md", root / "CONTRIBUTING.md", root / "fuzz/known/README.md"]
    pages += sorted((root / "docs").rglob("*.md"))
    broken = checked = 0
    for page in pages:
        text = FENCE.sub("", page.read_text(encoding="utf-8"))
        for target in LINK.findall(text):
            if re.match(r"[a-z]+:", target):
                continue  # a web address
            checked += 1
            path, _, anchor = target.partition("#")
            dest = (page.parent / path).resolve() if path else page
            problem = None
            if not dest.exists():
                problem = "no such file"
            elif anchor and (dest.suffix != ".md" or anchor not in anchors(dest)):
                problem = "no such heading"
            if problem:
                broken += 1
                print(f"{page.relative_to(root)}: {target}: {problem}")
    print(f"{checked} relative links in {len(pages)} pages, {broken} broken")
    return 1 if broken else 0


if __name__ == "__main__":
    sys.exit(main())
