"""Markdown report helpers shared by the bench scripts (standard library only)."""

import os
import platform
import subprocess


def fmt(x, digits=4):
    """A number for a table cell: n/a for None, integers as they are, else `digits` significant."""
    if x is None:
        return "n/a"
    if isinstance(x, int):
        return str(x)
    if x == 0:
        return "0"
    if abs(x) >= 100:
        return f"{x:.0f}"
    return f"{x:.{digits}g}"


def table(head, rows):
    lines = ["| " + " | ".join(head) + " |", "|" + "|".join("---" for _ in head) + "|"]
    lines += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(lines)


def load_avg():
    return " ".join(f"{x:.2f}" for x in os.getloadavg())


def machine():
    """Cores and CPU model, for the report's machine line."""
    model = platform.processor() or "unknown"
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    model = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return f"{os.cpu_count()} cores (nproc), {model}"


def commit(repo):
    """HEAD's short hash, marked when the working tree has uncommitted changes."""
    def git(*a):
        r = subprocess.run(["git", "-C", repo] + list(a), capture_output=True, text=True)
        return r.stdout.strip() if r.returncode == 0 else ""
    head = git("rev-parse", "--short", "HEAD") or "unknown"
    dirty = git("status", "--porcelain", "--untracked-files=no")
    return head + (" (working tree has uncommitted changes)" if dirty else "")
