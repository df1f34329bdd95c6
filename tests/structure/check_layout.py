#!/usr/bin/env python3
"""The dependency rules of exoleg's layout (README, "Layout"), checked from the #include lines.

  1. Exactly one library header includes SUNDIALS: include/exoleg/sim/cvode.hpp.
  2. Nothing the control layer or the firmware includes reaches it (transitively).
  3. The layer order of the library's folders (README, "Layout"): a header of folder A
     includes only headers of A itself and of the folders below A,

         core < model < dynamics < linear < sim < control < paper
                        dynamics < ident < control
                        dynamics < export

     (LAYERS: each folder with the folders right below it; "below" is the transitive closure).
     So dynamics/ includes nothing of sim/, no header outside control/ and paper/ includes a
     control header, and nothing but the umbrella exoleg/exoleg.hpp includes export/. A header
     directly in include/exoleg/ (the umbrella) may include any folder; a new folder fails the
     check until it is placed in LAYERS.
  4. The library includes nothing from src/, firmware/ or bench/: its quoted includes are all
     exoleg/ headers, and its angle-bracket includes are the standard library, Eigen, and
     SUNDIALS (rule 1).
  5. firmware/ and src/ include nothing of each other.
  6. The tests mirror the library (where the tree has a tests/ folder): every library folder
     has its tests in tests/<folder>/ (a test_*.cpp), except those of TESTED_ELSEWHERE.
  7. The faces call the library, never each other: io/ and the Python extension (python/src/)
     include nothing of the CLI (src/), and python/CMakeLists.txt compiles no file of it.

Usage: check_layout.py ROOT      checks the tree at ROOT; exit 0 when every rule holds, 1 with
                                 one line per violation otherwise
       check_layout.py --self-test
                                 builds small trees that break each rule and checks that every
                                 one is reported (so the check itself can fail)
"""
import os
import re
import sys
import tempfile

INCLUDE_RE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]', re.M)
SUNDIALS_PREFIXES = ("cvode/", "cvodes/", "sundials/", "nvector/", "sunlinsol/", "sunmatrix/",
                     "sunnonlinsol/", "arkode/", "ida/", "kinsol/")
CVODE_HEADER = "exoleg/sim/cvode.hpp"
# The layer order (rule 3): each library folder and the folders right below it.
LAYERS = {
    "core": (),
    "model": ("core",),
    "dynamics": ("model",),
    "linear": ("dynamics",),
    "sim": ("linear",),
    "ident": ("dynamics",),
    "export": ("dynamics",),
    "control": ("sim", "ident"),
    "paper": ("control",),
}
# Rule 6's exceptions: library folders whose tests are elsewhere, and where.
TESTED_ELSEWHERE = {"paper": "end to end by the CLI test 'cli: reproduce' (tests/cli)"}
SOURCE_EXT = (".hpp", ".h", ".cpp", ".cc")


def strip_comments(text):
    text = re.sub(r"/\*.*?\*/", "", text, flags=re.S)
    return re.sub(r"//[^\n]*", "", text)


def strip_cmake_comments(text):
    return re.sub(r"#[^\n]*", "", text)


def includes_of(path):
    with open(path, encoding="utf-8") as f:
        return INCLUDE_RE.findall(strip_comments(f.read()))


def files_under(root, sub):
    base = os.path.join(root, sub)
    for dirpath, _, names in os.walk(base):
        for n in sorted(names):
            if n.endswith(SOURCE_EXT):
                yield os.path.join(dirpath, n)


def is_std_header(name):
    # <vector>, <cstdint>, <atomic> ...: no directory and no extension (or a C header .h
    # without a directory, e.g. <stdint.h>, <math.h>).
    return "/" not in name and ("." not in name or name.endswith(".h"))


def below(folder, layers=LAYERS):
    """The folders that a header of `folder` may include: itself and everything below it."""
    seen, pending = set(), [folder]
    while pending:
        f = pending.pop()
        if f not in seen:
            seen.add(f)
            pending.extend(layers.get(f, ()))
    return seen


def folder_of(header):
    """exoleg/sim/rk4.hpp -> "sim"; exoleg/exoleg.hpp (the umbrella) -> None."""
    parts = header.split("/")
    return parts[1] if len(parts) > 2 else None


def check(root, layers=LAYERS):
    problems = []
    lib_root = os.path.join(root, "include")
    lib = {}  # "exoleg/..." -> [(kind, target)]
    for path in files_under(root, "include/exoleg"):
        lib[os.path.relpath(path, lib_root)] = includes_of(path)

    # Rule 1 and 4: what the library includes.
    sundials_users = []
    for name, incs in sorted(lib.items()):
        for kind, target in incs:
            if kind == '"':
                if not target.startswith("exoleg/"):
                    problems.append(f"rule 4: {name} includes \"{target}\" (the library includes "
                                    "only exoleg/ headers)")
                elif target not in lib:
                    problems.append(f"rule 4: {name} includes \"{target}\", which is not a "
                                    "library header")
            else:
                if target.startswith(SUNDIALS_PREFIXES):
                    sundials_users.append(name)
                elif target.startswith("exoleg/"):
                    if target not in lib:
                        problems.append(f"rule 4: {name} includes <{target}>, which is not a "
                                        "library header")
                elif not (target.startswith("Eigen/") or target.startswith("unsupported/Eigen/")
                          or is_std_header(target)):
                    problems.append(f"rule 4: {name} includes <{target}> (allowed: the standard "
                                    "library, Eigen, and SUNDIALS in the CVODE backend)")
    users = sorted(set(sundials_users))
    if users != [CVODE_HEADER]:
        problems.append(f"rule 1: SUNDIALS is included by {users or 'no header'}; exactly one "
                        f"library header may include it: {CVODE_HEADER}")

    def closure(start):
        seen, pending = set(), list(start)
        while pending:
            h = pending.pop()
            if h in seen or h not in lib:
                continue
            seen.add(h)
            pending.extend(t for _, t in lib[h] if t.startswith("exoleg/"))
        return seen

    # Rule 2: the control layer and the firmware never reach the CVODE backend.
    for name in sorted(lib):
        if name.startswith("exoleg/control/") and CVODE_HEADER in closure([name]):
            problems.append(f"rule 2: the control header {name} reaches {CVODE_HEADER}")
    for path in files_under(root, "firmware"):
        direct = [t for _, t in includes_of(path) if t.startswith("exoleg/")]
        if CVODE_HEADER in closure(direct):
            problems.append(f"rule 2: {os.path.relpath(path, root)} reaches {CVODE_HEADER}")
        if any(t.startswith(SUNDIALS_PREFIXES) for _, t in includes_of(path)):
            problems.append(f"rule 2: {os.path.relpath(path, root)} includes SUNDIALS")

    # Rule 3: the layer order.
    for name, incs in sorted(lib.items()):
        folder = folder_of(name)
        if folder is None:
            continue  # the umbrella
        if folder not in layers:
            problems.append(f"rule 3: {name} is in a folder the layer order does not place "
                            f"({folder}/; add it to LAYERS and to the README's Layout)")
            continue
        allowed = below(folder, layers)
        for _, target in incs:
            if not target.startswith("exoleg/"):
                continue
            other = folder_of(target)
            if other is None or other not in allowed:
                problems.append(f"rule 3: {name} includes {target}, but {other or 'the umbrella'}"
                                f"{'/' if other else ''} is not below {folder}/ in the layer "
                                f"order (allowed: {', '.join(sorted(allowed))})")

    # Rule 5: firmware/ and src/ include nothing of each other.
    def own_headers(sub):
        return {os.path.relpath(p, os.path.join(root, sub)) for p in files_under(root, sub)}

    for this, other in (("firmware", "src"), ("src", "firmware")):
        theirs = own_headers(other)
        for path in files_under(root, this):
            for _, target in includes_of(path):
                if target.startswith(f"{other}/") or target.startswith(f"../{other}/") or (
                        target in theirs and not os.path.exists(
                            os.path.join(os.path.dirname(path), target)) and not os.path.exists(
                                os.path.join(root, this, target))):
                    problems.append(f"rule 5: {os.path.relpath(path, root)} includes {target} "
                                    f"from {other}/")

    # Rule 7: io/ and python/src/ include nothing of src/; python/ compiles nothing of it.
    cli_headers = own_headers("src")
    for this in ("io", "python/src"):
        for path in files_under(root, this):
            for kind, target in includes_of(path):
                if kind == '"' and (target.startswith(("src/", "../")) or target in cli_headers):
                    problems.append(f"rule 7: {os.path.relpath(path, root)} includes {target} "
                                    "from src/ (the faces call the library and io/, not the CLI)")
    py_cmake = os.path.join(root, "python", "CMakeLists.txt")
    if os.path.exists(py_cmake):
        with open(py_cmake, encoding="utf-8") as f:
            text = strip_cmake_comments(f.read())
        if re.search(r"PROJECT_SOURCE_DIR\}/src\b|\.\./src\b", text):
            problems.append("rule 7: python/CMakeLists.txt names a file of src/ (the extension "
                            "binds the library and io/, not the CLI)")

    # Rule 6: tests/<folder>/ for each library folder.
    if os.path.isdir(os.path.join(root, "tests")):
        folders = sorted({f for f in map(folder_of, lib) if f is not None})
        for folder in folders:
            if folder in TESTED_ELSEWHERE:
                continue
            d = os.path.join(root, "tests", folder)
            if not (os.path.isdir(d) and any(n.startswith("test_") and n.endswith(".cpp")
                                             for n in os.listdir(d))):
                problems.append(f"rule 6: include/exoleg/{folder}/ has no tests in tests/{folder}/ "
                                "(a test_*.cpp), nor an entry in TESTED_ELSEWHERE")
    return problems


def self_test():
    def tree(files):
        d = tempfile.mkdtemp(prefix="exoleg_layout_")
        for rel, text in files.items():
            p = os.path.join(d, rel)
            os.makedirs(os.path.dirname(p), exist_ok=True)
            with open(p, "w", encoding="utf-8") as f:
                f.write(text)
        return d

    good = {
        "include/exoleg/exoleg.hpp": '#include "exoleg/core/types.hpp"\n'
                                     '#include "exoleg/control/c.hpp"\n',
        "include/exoleg/core/types.hpp": "#include <Eigen/Core>\n#include <cstdint>\n",
        "include/exoleg/dynamics/d.hpp": '#include "exoleg/core/types.hpp"\n',
        "include/exoleg/sim/rk4.hpp": '#include "exoleg/dynamics/d.hpp"\n',
        "include/exoleg/sim/cvode.hpp": '#include <cvode/cvode.h>\n#include "exoleg/core/types.hpp"\n',
        "include/exoleg/export/e.hpp": '#include "exoleg/dynamics/d.hpp"\n',
        "include/exoleg/control/c.hpp": '#include "exoleg/core/types.hpp"\n'
                                        '#include "exoleg/sim/rk4.hpp"\n',
        "include/exoleg/paper/p.hpp": '#include "exoleg/control/c.hpp"\n',
        "firmware/core/loop.hpp": '#include "exoleg/control/c.hpp"\n',
        "src/main.cpp": '#include "cli.hpp"\n#include "exoleg/sim/cvode.hpp"\n',
        "src/cli.hpp": "// #include \"core/loop.hpp\" in a comment is not an include\n",
    }
    assert check(tree(good)) == [], check(tree(good))
    cases = {
        "rule 1": {"include/exoleg/core/types.hpp": "#include <sundials/sundials_types.h>\n"},
        "rule 2": {"include/exoleg/control/c.hpp": '#include "exoleg/sim/cvode.hpp"\n'},
        "rule 2 ": {"firmware/core/loop.hpp": '#include "exoleg/sim/cvode.hpp"\n'},
        "rule 3": {"include/exoleg/core/types.hpp": '#include "exoleg/control/c.hpp"\n'},
        "rule 3 ": {"include/exoleg/dynamics/d.hpp": '#include "exoleg/sim/rk4.hpp"\n'},
        "rule 3  ": {"include/exoleg/control/c.hpp": '#include "exoleg/export/e.hpp"\n'},
        "rule 3   ": {"include/exoleg/sim/rk4.hpp": '#include "exoleg/exoleg.hpp"\n'},
        "rule 3    ": {"include/exoleg/plants/p.hpp": '#include "exoleg/core/types.hpp"\n'},
        "rule 4": {"include/exoleg/core/types.hpp": '#include "cli.hpp"\n'},
        "rule 4 ": {"include/exoleg/core/types.hpp": "#include <boost/any.hpp>\n"},
        "rule 5": {"src/main.cpp": '#include "core/loop.hpp"\n'},
        "rule 5 ": {"firmware/core/loop.hpp": '#include "../../src/cli.hpp"\n#include "src/cli.hpp"\n'},
    }
    cases["rule 7"] = {"io/src/csv.cpp": '#include "cli.hpp"\n'}
    cases["rule 7 "] = {"python/src/core.cpp": '#include "src/cli.hpp"\n'}
    cases["rule 7  "] = {"python/CMakeLists.txt": 'add_library(x "${PROJECT_SOURCE_DIR}/src/a.cpp")\n'}
    cases["rule 6"] = {"tests/core/test_types.cpp": "", "tests/dynamics/test_d.cpp": "",
                       "tests/export/test_e.cpp": "", "tests/sim/test_rk4.cpp": "",
                       "tests/control/helper.hpp": ""}
    for rule, change in cases.items():
        files = dict(good)
        files.update(change)
        found = check(tree(files))
        if not any(p.startswith(rule.strip() + ":") for p in found):
            print(f"self-test: a tree that breaks {rule.strip()} was not reported: {found}")
            return 1
    mirrored = dict(good)
    mirrored.update(cases["rule 6"])
    mirrored["tests/control/test_c.cpp"] = ""
    assert check(tree(mirrored)) == [], check(tree(mirrored))
    print(f"self-test: {len(cases)} broken trees reported, the layout of a good tree accepted")
    return 0


def main(argv):
    if len(argv) == 2 and argv[1] == "--self-test":
        return self_test()
    if len(argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    problems = check(argv[1])
    for p in problems:
        print(p)
    if problems:
        return 1
    print("layout: every dependency rule holds")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
