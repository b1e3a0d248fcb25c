#!/usr/bin/env python3
"""Checks the relative links of the documentation: every markdown link and image target in
README.md, the other top-level *.md and docs/**/*.md must exist, and a `#anchor` must name a
heading of its page (GitHub's slugs: lower case, punctuation dropped, spaces to hyphens,
repeats numbered -1, -2, ...). Links to http(s) and mailto are not followed.

Usage:  python3 scripts/dev/check_links.py [ROOT]     (default: the repository root)
        python3 scripts/dev/check_links.py --self-test  (the check finds what it must find)
Exit 0 when every link resolves, 1 with one line per broken link (FILE:LINE: target: why).
Python 3 standard library only; registered with ctest (docs_links_resolve).
"""
import glob
import os
import re
import sys

# [text](target) and ![alt](target); the target ends at whitespace or the closing parenthesis
# (an optional "title" may follow). Reference definitions: [label]: target.
INLINE = re.compile(r'!?\[(?:[^\[\]]|\[[^\]]*\])*\]\(\s*<?([^)\s>]+)>?(?:\s+"[^"]*")?\s*\)')
REFERENCE = re.compile(r'^\s{0,3}\[[^\]]+\]:\s*<?(\S+?)>?(?:\s+"[^"]*")?\s*$')
HEADING = re.compile(r'^\s{0,3}(#{1,6})\s+(.*?)\s*#*\s*$')
FENCE = re.compile(r'^\s{0,3}(```|~~~)')
CODE_SPAN = re.compile(r'(`+)(.+?)\1')


def slug(text):
    """GitHub's anchor for a heading's text."""
    text = re.sub(r'!?\[([^\]]*)\]\([^)]*\)', r'\1', text)   # links: their text
    text = text.replace('`', '')
    text = re.sub(r'<[^>]+>', '', text)
    text = text.strip().lower()
    text = re.sub(r'[^\w\- ]', '', text)
    return text.replace(' ', '-')


def lines_outside_code(path):
    """(line number, text) of the lines outside fenced code blocks."""
    fenced = None
    with open(path, encoding='utf-8') as f:
        for number, line in enumerate(f, 1):
            m = FENCE.match(line)
            if m:
                if fenced is None:
                    fenced = m.group(1)
                elif m.group(1) == fenced:
                    fenced = None
                continue
            if fenced is None:
                yield number, line.rstrip('\n')


def anchors(path, cache={}):
    if path not in cache:
        seen, found = {}, set()
        for _, line in lines_outside_code(path):
            m = HEADING.match(line)
            if not m:
                continue
            base = slug(m.group(2))
            n = seen.get(base, 0)
            seen[base] = n + 1
            found.add(base if n == 0 else '%s-%d' % (base, n))
        cache[path] = found
    return cache[path]


def targets(path):
    for number, line in lines_outside_code(path):
        m = REFERENCE.match(line)
        if m:
            yield number, m.group(1)
            continue
        for m in INLINE.finditer(CODE_SPAN.sub(lambda s: ' ' * len(s.group(0)), line)):
            yield number, m.group(1)


def check(root):
    pages = sorted(set(glob.glob(os.path.join(root, '*.md')) +
                       glob.glob(os.path.join(root, 'docs', '**', '*.md'), recursive=True)))
    problems, count = [], 0
    for page in pages:
        for number, target in targets(page):
            if re.match(r'^[a-z][a-z0-9+.-]*:', target, re.I):    # http:, https:, mailto:
                continue
            count += 1
            where = '%s:%d: %s' % (os.path.relpath(page, root), number, target)
            file_part, _, anchor = target.partition('#')
            dest = os.path.normpath(os.path.join(os.path.dirname(page), file_part)) if file_part else page
            if not os.path.exists(dest):
                problems.append('%s: %s does not exist' % (where, os.path.relpath(dest, root)))
            elif anchor and dest.endswith('.md') and anchor.lower() not in anchors(dest):
                problems.append('%s: no heading with that anchor in %s' % (where, os.path.relpath(dest, root)))
    return pages, count, problems


def self_test():
    """A small tree with one good and one broken link of each kind: only the broken are reported."""
    import tempfile
    with tempfile.TemporaryDirectory() as root:
        os.makedirs(os.path.join(root, 'docs', 'img'))
        open(os.path.join(root, 'docs', 'img', 'a.png'), 'w').close()
        with open(os.path.join(root, 'README.md'), 'w', encoding='utf-8') as f:
            f.write('# Title\n\n## Point caches (`--format pc2` / `mdd`)\n\n'
                    '![ok](docs/img/a.png) ![bad](docs/img/b.png) [ok](docs/X.md#painting-γ-in-blender)\n'
                    '[ok](#point-caches---format-pc2--mdd) [bad](#point-caches) `[code](nothere.md)`\n'
                    '[ok](https://example.com/x.md) [ref]: docs/missing.md\n\n[ref]: docs/missing.md\n'
                    '```\n[in a fence](nothere.md)\n```\n')
        with open(os.path.join(root, 'docs', 'X.md'), 'w', encoding='utf-8') as f:
            f.write('# X\n\n## Painting γ in Blender\n\n[up](../README.md#title) [bad](../README.md#nope)\n'
                    '[ok](img/a.png#x.md) [ok](img/a.png)\n')
        _, count, problems = check(root)
        broken = sorted(p.split(': ')[1] for p in problems)
        want = sorted(['#point-caches', '../README.md#nope', 'docs/img/b.png', 'docs/missing.md'])
        if broken != want:
            print('check_links self-test: reported %s, expected %s' % (broken, want))
            return 1
        print('check_links self-test: %d links, the %d broken ones reported' % (count, len(want)))
        return 0


def main():
    if sys.argv[1:] == ['--self-test']:
        return self_test()
    root = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else
                           os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..'))
    pages, count, problems = check(root)
    for p in problems:
        print(p)
    print('check_links: %d relative links in %d pages, %d broken' % (count, len(pages), len(problems)))
    return 1 if problems else 0


if __name__ == '__main__':
    sys.exit(main())
