"""Writing one tool's section of bench/RESULTS.md between <!-- NAME:begin --> / <!-- NAME:end -->
markers, leaving every other section intact."""
import datetime
import os
import re
import shlex
import sys

RESULTS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "RESULTS.md")


def machine():
    """'N cores, <CPU model>' from nproc and /proc/cpuinfo."""
    model = "unknown CPU"
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    model = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return "%d cores (nproc), %s" % (os.cpu_count() or 0, model)


def command_line():
    return " ".join(shlex.quote(a) for a in ["/usr/bin/python3"] + sys.argv)


def header(title):
    return ("## %s\n\nDate: %s. Machine: %s.\nCommand (from the project root): `%s`\n"
            % (title, datetime.date.today().isoformat(), machine(), command_line()))


def table(columns, rows):
    """Markdown table from column names and rows of already formatted cells."""
    out = ["| " + " | ".join(columns) + " |", "|" + "---|" * len(columns)]
    for r in rows:
        out.append("| " + " | ".join(str(c) for c in r) + " |")
    return "\n".join(out) + "\n"


def write_section(name, body, path=RESULTS):
    """Replace the section delimited by <!-- name:begin --> ... <!-- name:end --> (append if
    absent) with body."""
    begin, end = "<!-- %s:begin -->" % name, "<!-- %s:end -->" % name
    block = "%s\n%s\n%s" % (begin, body.rstrip() + "\n", end)
    text = ""
    if os.path.exists(path):
        with open(path) as f:
            text = f.read()
    pat = re.compile(re.escape(begin) + r".*?" + re.escape(end), re.S)
    if pat.search(text):
        text = pat.sub(lambda _: block, text)
    else:
        if not text:
            text = "# tfwarp benchmark results\n\nEach section is rewritten by the script named in it.\n"
        text = text.rstrip("\n") + "\n\n" + block + "\n"
    with open(path, "w") as f:
        f.write(text)
