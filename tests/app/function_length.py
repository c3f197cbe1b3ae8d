#!/usr/bin/env python3
"""Fails when a function in the given C++ files or folders is longer than --max lines.

A function's length runs from the first line of its signature to its closing brace. Comments,
string and character literals are blanked first, so braces in them do not count. A brace opens a
function body when, at namespace or class scope, the text before it (since the previous ';', '{'
or '}') has a parameter list and is not a declaration of a namespace, class or initialised
variable; lambdas and blocks inside a function count toward that function.
"""
import argparse
import pathlib
import re
import sys

CONTAINER = re.compile(r"\b(namespace|struct|class|union|enum|extern)\b")


def blank(text):
    """Comments and literals replaced by spaces (newlines kept, so line numbers stay)."""
    out, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith('//', i):
            j = text.find('\n', i)
            j = n if j < 0 else j
            out.append(' ' * (j - i))
            i = j
        elif text.startswith('/*', i):
            j = text.find('*/', i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r'[^\n]', ' ', text[i:j]))
            i = j
        elif text.startswith('R"', i):  # raw string R"delim( ... )delim"
            k = text.find('(', i)
            delim = text[i + 2:k]
            j = text.find(')' + delim + '"', k)
            j = n if j < 0 else j + len(delim) + 2
            out.append(re.sub(r'[^\n]', ' ', text[i:j]))
            i = j
        elif c in '"\'' and not (c == "'" and i > 0 and text[i - 1].isalnum()):  # (1'000'000 separators)
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == '\\' else 1
            out.append(' ' * (min(j, n - 1) - i + 1))
            i = j + 1
        else:
            out.append(c)
            i += 1
    return ''.join(out)


def functions(text):
    """(name, first line, last line) of every function body at namespace or class scope."""
    src = blank(text)
    stack = []  # per open brace: 'container', 'function' or 'other'
    start = 0  # where the current declaration's text begins
    found = []
    for i, c in enumerate(src):
        if c == '{':
            head = src[start:i]
            inside_function = any(k != 'container' for k in stack)
            if inside_function:
                kind = 'other'
            elif CONTAINER.search(head) and '(' not in head.split('{')[-1].split(':')[0]:
                kind = 'container'
            elif ')' in head and not re.search(r'=\s*$', head) and not re.search(r'\)\s*=', head):
                kind = 'function'
                first = start + len(head) - len(head.lstrip())
                bare = head
                while re.search(r'<[^<>]*>', bare):  # template arguments hide the name (std::function<T(U)> f())
                    bare = re.sub(r'<[^<>]*>', '', bare)
                name = re.findall(r'([~\w:]+)\s*\(', bare)
                stack.append(kind)
                found.append([name[0] if name else '?', src.count('\n', 0, first) + 1, None, len(stack)])
                start = i + 1
                continue
            else:
                kind = 'other'
            stack.append(kind)
            start = i + 1
        elif c == '}':
            if stack:
                if stack[-1] == 'function':
                    for f in reversed(found):
                        if f[2] is None and f[3] == len(stack):
                            f[2] = src.count('\n', 0, i) + 1
                            break
                stack.pop()
            start = i + 1
        elif c == ';' and not any(k != 'container' for k in stack):
            start = i + 1
    return [(f[0], f[1], f[2]) for f in found if f[2] is not None]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('paths', nargs='+', type=pathlib.Path)
    ap.add_argument('--max', type=int, default=150)
    a = ap.parse_args()
    files = []
    for p in a.paths:
        files += sorted(p.glob('*.cpp')) + sorted(p.glob('*.hpp')) if p.is_dir() else [p]
    if not files:
        sys.exit(f'no C++ files in {" ".join(map(str, a.paths))}')
    bad = 0
    for f in files:
        for name, first, last in functions(f.read_text(encoding='utf-8')):
            if last - first + 1 > a.max:
                print(f'{f}:{first}: {name} is {last - first + 1} lines (at most {a.max})')
                bad += 1
    if bad:
        sys.exit(1)
    print(f'{len(files)} files: every function at most {a.max} lines')


if __name__ == '__main__':
    main()
