"""Markdown report helpers shared by the bench scripts (standard library only)."""

import os
import platform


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
