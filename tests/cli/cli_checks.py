"""What the end-to-end checks of the `exoleg` tool (check_animate.py, check_export.py) share:
a tally of checks that prints each failure, running the tool, and the contract of a rejected
input (exit status 2, one line on stderr that starts with "exoleg: ", nothing on stdout, no
temporary file left)."""
import os
import subprocess


class Checks:
    """check(cond, what) counts a check and prints `NAME: FAIL: what` when cond is false."""

    def __init__(self, name):
        self.name = name
        self.passed = 0
        self.failed = 0

    def __call__(self, cond, what):
        if cond:
            self.passed += 1
        else:
            self.failed += 1
            print(f"{self.name}: FAIL: {what}")

    def rejected(self, r, what):
        """The completed run r was refused as bad input."""
        lines = r.stderr.splitlines()
        self(r.returncode == 2 and r.stdout == "" and len(lines) == 1 and
             lines[0].startswith("exoleg: "),
             f"{what}: exit {r.returncode}, stderr {r.stderr!r}")

    def no_temporary_files(self, work):
        self(not [f for f in os.listdir(work) if ".tmp" in f], "temporary files left behind")

    def summary(self):
        """Prints the tally; the exit status (1 if any check failed)."""
        print(f"{self.name}: {self.passed} passed, {self.failed} failed")
        return 1 if self.failed else 0


def run(exe, *args):
    return subprocess.run([exe, *args], capture_output=True, text=True)
