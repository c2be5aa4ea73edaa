#!/usr/bin/env python3
"""Size limits of the source tree (issue 12): no file over 500 lines, no function over 80 lines, and no call or
declaration with more than 6 parameters (group them in an options struct instead).

  scripts/check_sizes.py [--all] [ROOT]

Prints every excess as `path:line: what`, then one summary line, and exits 1 if any excess is not listed in
scripts/check_sizes_allow.txt (known exceptions, none since graph/ was split by stage; a call to a function whose
declaration is listed there is allowed too). With --all it also prints the allowed ones. Standard library only (Debian's python3). The C++ is read with a small scanner, not a
parser: comments, strings and character literals are blanked, then braces are matched. A function is a brace block
whose head has a parameter list and that does not sit inside another function; lambdas count towards the function
they are written in. printf-style calls (a format string and its values) are not held to the parameter limit.
"""
import os
import re
import sys

MAX_FILE_LINES = 500
MAX_FUNCTION_LINES = 80
MAX_PARAMETERS = 6
SOURCE_DIRS = ["core", "eval", "baselines", "graph", "sim", "apps", "bench", "fuzz", "tests"]
EXTENSIONS = (".cc", ".h")
VARIADIC_FORMATTERS = {"printf", "fprintf", "snprintf", "sprintf", "vsnprintf", "Printf", "StrFormat"}
NOT_CALLS = {"if", "for", "while", "switch", "return", "sizeof", "catch", "decltype", "static_assert", "alignof",
             "defined", "noexcept", "__attribute__", "format"}


def blank_comments_and_strings(text):
    """The text with comments, string and character literals replaced by spaces (newlines kept)."""
    out = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c == 'R' and text.startswith('R"', i) and (i == 0 or not (text[i - 1].isalnum() or text[i - 1] == "_")):
            m = re.match(r'R"([^(\s]*)\(', text[i:])
            if not m:
                out.append(c)
                i += 1
                continue
            end = text.find(")" + m.group(1) + '"', i)
            j = n if end < 0 else end + len(m.group(1)) + 2
            out.append('""' + re.sub(r"[^\n]", " ", text[i + 2:j]))
            i = j
        elif c in "\"'":
            if c == "'" and i > 0 and text[i - 1].isalnum():  # A digit separator (1'000), not a literal.
                out.append(c)
                i += 1
                continue
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == "\\" else 1
            j = min(j + 1, n)
            out.append(c + " " * (j - i - 2) + c if j - i >= 2 else text[i:j])
            i = j
        else:
            out.append(c)
            i += 1
    return "".join(out)


def blank_preprocessor(text):
    """Preprocessor lines (with their continuations) blanked."""
    lines = text.split("\n")
    keep = []
    cont = False
    for line in lines:
        if cont or line.lstrip().startswith("#"):
            cont = line.rstrip().endswith("\\")
            keep.append(" " * len(line))
        else:
            keep.append(line)
    return "\n".join(keep)


def count_parameters(arglist):
    """Top-level comma-separated items of a parenthesised list's inside ("" is 0)."""
    if not arglist.strip() or arglist.strip() == "void":
        return 0
    depth = 0
    angle = 0
    items = 1
    prev = ""
    for k, ch in enumerate(arglist):
        if ch in "([{":
            depth += 1
        elif ch in ")]}":
            depth -= 1
        elif ch == "<" and (prev.isalnum() or prev in "_:") and arglist[k + 1:k + 2] not in ("<", "="):
            angle += 1
        elif ch == ">" and angle > 0 and prev != "-":
            angle -= 1
        elif ch == "," and depth == 0 and angle == 0:
            items += 1
        prev = ch
    return items


def matching(text, i, open_ch, close_ch):
    """Index of the bracket closing the one at i."""
    depth = 0
    for j in range(i, len(text)):
        if text[j] == open_ch:
            depth += 1
        elif text[j] == close_ch:
            depth -= 1
            if depth == 0:
                return j
    return len(text) - 1


def line_of(text, index):
    return text.count("\n", 0, index) + 1


def scan(path, text):
    """(functions, calls): functions as (name, first line, lines); calls and declarations with too many parameters
    as (line, name, count)."""
    code = blank_preprocessor(blank_comments_and_strings(text))
    functions = []
    too_many = []
    # Brace blocks: a stack of kinds ("scope" for namespace/class/struct/enum/extern/initialiser, "function").
    stack = []
    head_start = 0  # Where the current statement or head began.
    i = 0
    n = len(code)
    while i < n:
        ch = code[i]
        if ch == "{":
            head = code[head_start:i]
            in_function = any(kind == "function" for kind, _, _ in stack)
            kind = "block"
            if not in_function:
                h = head.strip()
                if re.search(r"\b(namespace|class|struct|union|enum)\b[^()]*$", h) or re.search(r'extern\s*""', h):
                    kind = "scope"
                elif re.search(r"\)\s*(const|override|final|noexcept|mutable|->[^{;]*|:[^;]*|\s)*$", h) and "(" in h \
                        and not re.search(r"=\s*$", h):
                    kind = "function"
                    m = re.search(r"([A-Za-z_~][\w:~<>]*)\s*\([^()]*(\([^()]*\)[^()]*)*\)?[^(]*$", h)
                    name_m = re.findall(r"([A-Za-z_~][\w:~]*)\s*\(", h)
                    name = name_m[0] if name_m else "?"
                    if name in ("operator",):
                        name = "operator"
                    # The head's own parameter list.
                    p = h.find("(")
                    if p >= 0:
                        close = matching(h, p, "(", ")")
                        count = count_parameters(h[p + 1:close])
                        if count > MAX_PARAMETERS:
                            too_many.append((line_of(code, head_start + len(head) - len(head.lstrip())), name, count,
                                             "declares"))
                    stack.append((kind, head_start + len(head) - len(head.lstrip()), name))
                    head_start = i + 1
                    i += 1
                    continue
            stack.append((kind, i, ""))
            head_start = i + 1
        elif ch == "}":
            if stack:
                kind, start, name = stack.pop()
                if kind == "function":
                    first = line_of(code, start)
                    last = line_of(code, i)
                    functions.append((name, first, last - first + 1))
            head_start = i + 1
        elif ch == ";":
            # A declaration at scope level: its parameter list.
            if not any(kind == "function" for kind, _, _ in stack):
                h = code[head_start:i]
                m = re.search(r"([A-Za-z_~][\w:~]*)\s*\(", h)
                if m and not re.search(r"\b(using|typedef|return)\b", h) and "=" not in h[:m.start()]:
                    p = m.end() - 1
                    close = matching(h, p, "(", ")")
                    count = count_parameters(h[p + 1:close])
                    if count > MAX_PARAMETERS:
                        too_many.append((line_of(code, head_start + len(h) - len(h.lstrip())), m.group(1), count,
                                         "declares"))
            head_start = i + 1
        i += 1
    # Calls inside function bodies (and anywhere else): name( ... ) with too many arguments.
    for m in re.finditer(r"([A-Za-z_][\w]*)\s*\(", code):
        name = m.group(1)
        if name in NOT_CALLS or name in VARIADIC_FORMATTERS:
            continue
        p = m.end() - 1
        close = matching(code, p, "(", ")")
        count = count_parameters(code[p + 1:close])
        if count > MAX_PARAMETERS:
            too_many.append((line_of(code, m.start()), name, count, "calls"))
    # A declaration is also found as a "call" by the second pass: keep one entry per line and name.
    seen = set()
    unique = []
    for line, name, count, what in sorted(too_many, key=lambda t: (t[0], t[3] != "declares")):
        if (line, name) in seen:
            continue
        seen.add((line, name))
        unique.append((line, name, count, what))
    return functions, unique


def load_allowlist(root):
    allowed = set()
    path = os.path.join(root, "scripts", "check_sizes_allow.txt")
    if os.path.exists(path):
        with open(path, encoding="utf-8") as f:
            for raw in f:
                line = raw.split("#", 1)[0].strip()
                if line:
                    allowed.add(line)
    return allowed


def main(argv):
    show_all = "--all" in argv
    args = [a for a in argv if a != "--all"]
    root = os.path.abspath(args[0]) if args else os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    allowed = load_allowlist(root)
    findings = []  # (key for the allowlist, message)
    for top in SOURCE_DIRS:
        for dirpath, dirnames, filenames in os.walk(os.path.join(root, top)):
            dirnames.sort()
            for fname in sorted(filenames):
                if not fname.endswith(EXTENSIONS):
                    continue
                full = os.path.join(dirpath, fname)
                rel = os.path.relpath(full, root)
                with open(full, encoding="utf-8", errors="replace") as f:
                    text = f.read()
                n_lines = text.count("\n") + (0 if text.endswith("\n") or not text else 1)
                if n_lines > MAX_FILE_LINES:
                    findings.append((f"{rel} file", f"{rel}:1: file of {n_lines} lines (limit {MAX_FILE_LINES})"))
                functions, calls = scan(rel, text)
                for name, first, length in functions:
                    if length > MAX_FUNCTION_LINES:
                        findings.append((f"{rel} function {name}",
                                         f"{rel}:{first}: function {name} of {length} lines "
                                         f"(limit {MAX_FUNCTION_LINES})"))
                for line, name, count, what in calls:
                    findings.append((f"{rel} {what} {name}",
                                     f"{rel}:{line}: {what} {name} with {count} parameters (limit {MAX_PARAMETERS})"))
    # A call follows its declaration: calling a function whose declaration is an allowed exception is allowed too
    # (a test may call the long signature it tests).
    declared = {k.split(" declares ", 1)[1] for k in allowed if " declares " in k}
    findings = [(k, msg) for k, msg in findings]
    follow = {k for k, _ in findings if " calls " in k and k.split(" calls ", 1)[1] in declared}
    allowed = allowed | follow
    bad = [(k, msg) for k, msg in findings if k not in allowed]
    for k, msg in findings:
        if k in allowed:
            if show_all:
                print(msg + "  [allowed: scripts/check_sizes_allow.txt]")
        else:
            print(msg)
    unused = sorted((allowed - follow) - {k for k, _ in findings})
    for k in unused:
        print(f"scripts/check_sizes_allow.txt: '{k}' no longer exceeds a limit; remove it")
    print(f"check_sizes: {len(bad)} excess(es) outside the allowlist, {len(findings) - len(bad)} allowed "
          f"(files > {MAX_FILE_LINES} lines, functions > {MAX_FUNCTION_LINES} lines, > {MAX_PARAMETERS} parameters)")
    return 1 if bad or unused else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
