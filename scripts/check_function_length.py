#!/usr/bin/env python3
"""Fails when a C++ function is longer than the project's limit of 80 lines.

  python scripts/check_function_length.py [--max 80] [--list N] [DIR_OR_FILE ...]

(default: cpp bindings apps bench). A function's length counts its lines from the line of its
parameter list's '(' to its closing brace, as lizard counts it; a lambda counts as part of the
function it is in. The scanner blanks comments, string and character literals (raw strings
too) and preprocessor lines, then matches braces: a brace opens a function body when the text
before it, back to the previous ';', '{' or '}' at that level, is a declarator (it ends in ')'
or a trailing return type, possibly followed by const/override/noexcept, or in a member
initialiser list) and is no control statement, class, namespace or lambda. The standard
library only, so that CI needs nothing beyond Python.
"""

from __future__ import annotations

import argparse
import pathlib
import re
import sys

SOURCE_SUFFIXES = {".cpp", ".hpp", ".hxx", ".h", ".cc"}
CONTROL = {"if", "for", "while", "switch", "catch", "do", "else", "try", "return"}
SCOPES = re.compile(r"\b(namespace|class|struct|union|enum)\b")
QUALIFIERS = re.compile(r"(\s+|\b(const|override|final|noexcept|mutable|volatile)\b|&&|&)$")
RAW_OPEN = re.compile(r'(?:u8|u|U|L)?R"([^()\\\s]{0,16})\(')


def blank(text: str) -> str:
    """text with comments, literals and preprocessor lines as spaces (newlines kept)."""
    out = list(text)
    i, n = 0, len(text)
    line_start = True

    def wipe(a: int, b: int) -> None:
        for k in range(a, b):
            if out[k] != "\n":
                out[k] = " "

    while i < n:
        c = text[i]
        if line_start and c == "#":  # a directive, with its continuation lines
            j = i
            while j < n and not (text[j] == "\n" and text[j - 1] != "\\"):
                j += 1
            wipe(i, j)
            i = j
            continue
        if c == "\n":
            line_start = True
            i += 1
            continue
        if not c.isspace():
            line_start = False
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            wipe(i, j)
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            wipe(i, j)
            i = j
        elif (m := RAW_OPEN.match(text, i)) and (i == 0 or not (text[i - 1].isalnum() or text[i - 1] == "_")):
            close = ")" + m.group(1) + '"'
            j = text.find(close, m.end())
            j = n if j < 0 else j + len(close)
            wipe(i, j)
            i = j
        elif c == '"' or (c == "'" and not is_digit_separator(text, i)):
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == "\\" else 1
            wipe(i, j + 1)
            i = j + 1
        else:
            i += 1
    return "".join(out)


def is_digit_separator(text: str, i: int) -> bool:
    """The ' of 1'000'000: inside a number literal."""
    j = i
    while j > 0 and (text[j - 1].isalnum() or text[j - 1] in "_'."):
        j -= 1
    return j < i and text[j].isdigit()


def strip_template(head: str) -> str:
    """head without a leading template <...> (its angle brackets balanced)."""
    s = head.lstrip()
    if not s.startswith("template"):
        return head
    k = s.find("<")
    if k < 0:
        return head
    depth = 0
    for j in range(k, len(s)):
        depth += {"<": 1, ">": -1}.get(s[j], 0)
        if depth == 0:
            return s[j + 1:]
    return head


def is_function_head(head: str) -> bool:
    s = strip_template(head).strip()
    if not s or "(" not in s:
        return False
    first = re.match(r"[A-Za-z_]\w*", s)
    if first and first.group(0) in CONTROL:
        return False
    if SCOPES.search(s.split("(")[0]):
        return False
    while True:  # drop trailing const, override, noexcept, &, &&
        t = QUALIFIERS.sub("", s)
        if t == s:
            break
        s = t
    if re.search(r"\]\s*(\([^()]*\))?\s*(mutable)?\s*(->.*)?$", s):  # a lambda
        return False
    return s.endswith(")") or s.endswith("}") or bool(re.search(r"\)\s*->[^;{}]*$", s))


def functions(text: str):
    """(first line, last line) of every function body not inside another function."""
    clean = blank(text)
    line_of = []
    line = 1
    for ch in clean:
        line_of.append(line)
        if ch == "\n":
            line += 1
    stack: list[tuple[str, int]] = []  # (kind, index of the '{')
    head_start = 0
    inside_function = 0
    for i, ch in enumerate(clean):
        if ch == ";" and not inside_function:
            head_start = i + 1
        elif ch == "{":
            if inside_function:
                stack.append(("block", i))
                continue
            head = clean[head_start:i]
            if is_function_head(head):
                body = strip_template(head)
                offset = i - len(head) + (len(head) - len(body))
                paren = clean.find("(", offset, i)
                stack.append(("function", paren if paren >= 0 else i))
                inside_function += 1
            elif SCOPES.search(head) or re.search(r"\b(extern|namespace)\b", head):
                stack.append(("scope", i))
                head_start = i + 1
            else:
                stack.append(("init", i))  # a brace initialiser: part of the declaration
        elif ch == "}":
            if not stack:
                continue
            kind, start = stack.pop()
            if kind == "function":
                inside_function -= 1
                yield line_of[start], line_of[i]
                head_start = i + 1
            elif kind == "scope":
                head_start = i + 1


def sources(paths: list[str]):
    for p in map(pathlib.Path, paths):
        if p.is_file():
            yield p
        else:
            yield from sorted(f for f in p.rglob("*") if f.suffix in SOURCE_SUFFIXES and f.is_file())


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("paths", nargs="*", default=["cpp", "bindings", "apps", "bench"])
    ap.add_argument("--max", type=int, default=80, help="longest function allowed [lines]")
    ap.add_argument("--list", type=int, default=None, metavar="N", help="print every function of N lines or more")
    args = ap.parse_args()
    too_long = []
    for f in sources(args.paths):
        for first, last in functions(f.read_text(encoding="utf-8", errors="replace")):
            length = last - first + 1
            if args.list is not None and length >= args.list:
                print(f"{f}:{first}: {length} lines")
            if length > args.max:
                too_long.append(f"{f}:{first}: a function of {length} lines (at most {args.max})")
    for t in too_long:
        print(t, file=sys.stderr)
    return 1 if too_long else 0


if __name__ == "__main__":
    sys.exit(main())
