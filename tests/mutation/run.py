#!/usr/bin/env python3
"""Mutation check: applies each mutation of mutations.txt to a copy of the tree, builds the unit
tests and runs them; a mutation the tests do not catch survives. Prints one line per mutation and
exits 1 if any survived. Run by hand (tests/README.md), not in CI: about a minute per mutation.

usage: tests/mutation/run.py [--work DIR] [--only TEXT]
"""
import argparse
import pathlib
import shutil
import subprocess
import sys
import time

here = pathlib.Path(__file__).resolve().parent
root = here.parent.parent


def mutations():
    for number, line in enumerate((here / "mutations.txt").read_text().splitlines(), 1):
        if not line.strip() or line.startswith("#"):
            continue
        parts = [p.strip() for p in line.split(" | ")]
        if len(parts) != 4:
            sys.exit(f"mutations.txt:{number}: expected 'name | file | from | to'")
        yield number, *parts


def run(command, cwd, timeout=None):
    return subprocess.run(command, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                          timeout=timeout)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--work", default="/tmp/motion-mutation", help="scratch folder for the copy and its build")
    parser.add_argument("--only", default="", help="run only the mutations whose name holds this text")
    args = parser.parse_args()
    work = pathlib.Path(args.work)
    source, build = work / "source", work / "build"
    data = (root.parent / "shared" / "data").resolve()

    # A copy of what git tracks (and what is changed in the work tree), built once.
    files = run(["git", "ls-files", "--cached", "--others", "--exclude-standard"], root).stdout.split()
    # The build goes too: sources are copied with their times, older than the objects a previous
    # run left, so a build kept from a run that ended on a mutation would keep that mutation.
    for folder in (source, build):
        if folder.exists():
            shutil.rmtree(folder)
    for name in files:
        target = source / name
        target.parent.mkdir(parents=True, exist_ok=True)
        if (root / name).is_file():
            shutil.copy2(root / name, target)
    configure = run(["cmake", "-S", str(source), "-B", str(build), "-DCMAKE_BUILD_TYPE=Release",
                     "-DMOTION_BUILD_TESTS=ON", f"-DMOTION_DATA_DIR={data}"], work)
    if configure.returncode:
        sys.exit("configure failed:\n" + configure.stdout)

    def build_and_test():
        made = run(["cmake", "--build", str(build), "-j2", "--target", "unit_tests"], work)
        if made.returncode:
            return "does not compile"
        try:
            tested = run([str(build / "tests" / "unit_tests")], work, timeout=900)
        except subprocess.TimeoutExpired:
            return "killed (timeout)"
        return "survived" if tested.returncode == 0 else "killed"

    baseline = build_and_test()
    if baseline != "survived":
        sys.exit(f"the unmutated tree does not pass its tests ({baseline})")
    survivors = 0
    for number, name, path, before, after in mutations():
        if args.only and args.only not in name:
            continue
        file = source / path
        text = file.read_text()
        if text.count(before) != 1:
            print(f"{name:40s} ERROR: mutations.txt:{number}: the text occurs {text.count(before)} times in {path}")
            survivors += 1
            continue
        start = time.time()
        file.write_text(text.replace(before, after))
        try:
            result = build_and_test()
        finally:
            file.write_text(text)
        if result != "killed" and result != "killed (timeout)":
            survivors += 1
        print(f"{name:40s} {result} ({time.time() - start:.0f} s)", flush=True)
    print(f"{survivors} survived" if survivors else "no survivor")
    return 1 if survivors else 0


if __name__ == "__main__":
    sys.exit(main())
