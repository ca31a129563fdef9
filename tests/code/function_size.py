#!/usr/bin/env python3
"""Fails when a function is longer than the house allows (the Shape issue): 80 lines in planner/,
100 in render/, widgets/ and app/. Counts a function's whole length, from the first line of its
signature to its closing brace (the house's style: the body indented, the closing brace at the
signature's indentation). Lambdas and local classes count towards the function that holds them.

    tests/code/function_size.py [SOURCE_DIR]   prints the offenders, exits 1 if there are any
    tests/code/function_size.py --self-test    checks the counting on made-up sources
"""
import pathlib
import re
import sys

LIMITS = {"planner": 80, "render": 100, "widgets": 100, "app": 100}
CONTROL = re.compile(r"^(\}\s*)?(if|for|while|switch|else|do|catch|try|case|return)\b")


def indent(line):
    return len(line) - len(line.lstrip(" "))


def functions(path):
    """(name, first line, lines from signature to closing brace) of each function in path: a line ending in `{` after
    a parameter list's `)` (or an initialiser list's `:`) that is not a control statement or a
    lambda, up to the first `}` at the indentation of the statement's first line or less (the
    house's clang-format layout)."""
    lines = path.read_text(encoding="utf-8", errors="replace").splitlines()
    found = []
    for i, line in enumerate(lines):
        text = line.strip()
        if not text.endswith("{") or text.startswith(("//", "#", "namespace", "extern")) or CONTROL.match(text):
            continue
        if "](" in text or "] (" in text or "= [" in text or ("=" in text.split("(")[0]):
            continue  # a lambda or an initialiser
        if not (")" in text or text.startswith(":")):
            continue
        first = i  # the statement's first line: a signature or a condition may wrap
        while first > 0 and lines[first - 1].strip() and not lines[first - 1].strip().endswith((";", "{", "}", ":")) \
                and not lines[first - 1].strip().startswith(("//", "#")):
            first -= 1
        if first != i and CONTROL.match(lines[first].strip()):
            continue
        k = indent(lines[first])
        end = i + 1
        while end < len(lines) and not (lines[end].strip().startswith("}") and indent(lines[end]) <= k):
            end += 1
        head = " ".join(l.strip() for l in lines[first:i + 1])
        names = re.findall(r"([~\w:]+)\s*\(", head)
        found.append((names[0] if names else text, first + 1, end - first + 1))
    return found


def self_test():
    """The counter on the layouts the house uses: a plain function, a wrapped signature, a
    constructor with an initialiser list, a member defined in its class, control blocks and
    lambdas inside (counted with their function), and one line under and over each limit."""
    import tempfile
    body = lambda n: "".join(f"  int v{i} = {i};\n" for i in range(n))
    source = (
        "namespace lw {\nint under(int a) {\n" + body(78) + "}\n\n"
        "int over(int a) {\n  if (a) {\n" + body(76) + "  }\n  auto f = [&](int x) {\n    return x;\n  };\n}\n\n"
        "Result wrapped(const A& a,\n               const B& b) {\n" + body(81) + "}\n\n"
        "Thing::Thing(int a)\n    : a_(a), b_(a) {\n" + body(81) + "}\n\n"
        "class Inner {\n public:\n  explicit Inner(int a) : a_(a) {\n" + "".join(f"    int v{i} = {i};\n" for i in range(81)) + "  }\n};\n"
        "}  // namespace lw\n")
    with tempfile.TemporaryDirectory() as d:
        path = pathlib.Path(d) / "planner" / "x.cpp"
        path.parent.mkdir()
        path.write_text(source)
        found = {name: lines for name, _, lines in functions(path)}
    expected = {"under": 80, "over": 83, "wrapped": 84, "Thing::Thing": 84, "Inner": 83}
    wrong = {k: (found.get(k), v) for k, v in expected.items() if found.get(k) != v}
    if wrong:
        print("function_size.py counts wrongly (found, expected):", wrong, "all found:", found)
        return 1
    print("function_size.py counts the house's layouts right")
    return 0


def main():
    if len(sys.argv) > 1 and sys.argv[1] == "--self-test":
        return self_test()
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).resolve().parents[2])
    offenders = []
    for room, limit in LIMITS.items():
        for path in sorted(list((root / room).rglob("*.cpp")) + list((root / room).rglob("*.h"))):
            for name, line, body in functions(path):
                if body > limit:
                    offenders.append(f"{path.relative_to(root)}:{line}: {name} has {body} lines (at most {limit} in {room}/)")
    for o in offenders:
        print(o)
    if offenders:
        print(f"{len(offenders)} function(s) too long: split them (docs/architecture.md, \"Function size\")")
        return 1
    print("every function within its room's limit")
    return 0


if __name__ == "__main__":
    sys.exit(main())
