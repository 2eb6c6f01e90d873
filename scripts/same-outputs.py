#!/usr/bin/env python3
"""Are two output snapshots (scripts/snapshot-outputs.sh) the same but for
what differs from run to run (run times, dates, the run's own paths)?

  python3 scripts/same-outputs.py OLD NEW

Compares every file byte for byte after masking: in JSON the keys of
times (time_ms, seconds, median_ms, fits_per_s, date, machine, commit,
command), the manifests' hashes of files that hold times and the hash of
the plugin binaries (it changes with any change to plugin code); in CSV the
time_ms column; in text the scratch folder's path, dates, progress lines,
the time columns of tables, numbers followed by "ms" or "/s", and bench.html's
figures (they plot speed). Prints each difference; exit 1 when there is one."""
import json
import os
import re
import sys

TIMES = {"time_ms", "seconds", "median_ms", "fits_per_s", "date", "machine", "commit", "command", "speed",
         "manifest_sha256",  # (a set's manifest hashes files that hold times)
         "plugins_sha256"}  # (a batch record's hash of the plugin binaries: any rebuild of them changes it)
TIME_COLUMNS = {"ms", "median ms", "fits/s", "time_ms"}
DATE = re.compile(r"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ")
SCRATCH = re.compile(r"/tmp/tmp\.\w+")


def masked_json(value):
    if isinstance(value, dict):
        return {k: "*" if k in TIMES else masked_json(v) for k, v in value.items()}
    if isinstance(value, list):
        return [masked_json(v) for v in value]
    if isinstance(value, str):
        return SCRATCH.sub("SCRATCH", value)
    return value


def masked_csv(text):
    lines = text.splitlines()
    if not lines:
        return text
    header = lines[0].split(",")
    if "time_ms" not in header:
        return text
    drop = header.index("time_ms")
    out = []
    for line in lines:  # time_ms comes before any quoted field in incal's CSVs
        cells = line.split(",")
        out.append(",".join(cells[:drop] + cells[drop + 1:]))
    return "\n".join(out)


def masked_tables(text):
    """Markdown and HTML tables with their time columns (by header) masked."""
    out, md_cols, html_cols = [], set(), set()
    for line in text.splitlines():
        if line.startswith("|"):
            cells = re.split(r"(?<!\\)\|", line)  # an escaped \| is inside a cell
            if not re.match(r"^\|\s*-", line) and all(not re.fullmatch(r"\s*[-0-9.]*\s*", c) for c in cells[1:-1]):
                md_cols = {i for i, c in enumerate(cells) if c.strip() in TIME_COLUMNS}
            else:
                line = "|".join("T" if i in md_cols else c for i, c in enumerate(cells))
        else:
            md_cols = set()
        if "<th>" in line:
            html_cols = {i for i, c in enumerate(re.findall(r"<th>(.*?)</th>", line)) if c in TIME_COLUMNS}
        elif "<td" in line and html_cols:
            cells = re.split(r"(<td[^>]*>.*?</td>)", line)
            k = -1
            for i, c in enumerate(cells):
                if c.startswith("<td"):
                    k += 1
                    if k in html_cols:
                        cells[i] = "<td>T</td>"
            line = "".join(cells)
        out.append(line)
    return "\n".join(out)


def masked_text(text):
    text = SCRATCH.sub("SCRATCH", DATE.sub("DATE", text))
    text = re.sub(r"([Cc]ommit:? )[0-9a-f]{7,40}", r"\1COMMIT", text)
    text = "\n".join(l for l in text.splitlines() if not re.match(r"^\[\d+/\d+", l))  # progress, in any order
    text = re.sub(r"\d+(\.\d+)?(e[-+]?\d+)? ?(ms|µs|s)\b", "T", masked_tables(text))
    return re.sub(r"\d+(\.\d+)?/s\b", "R/s", text)


def content(path):
    name = os.path.basename(path)
    raw = open(path, "rb").read()
    if name == "incal-manifest.json":
        return None  # hashes files that hold times; the files themselves are compared
    if name.endswith(".json"):
        return json.dumps(masked_json(json.loads(raw)), sort_keys=True)
    if name.endswith(".csv"):
        return masked_csv(raw.decode("utf-8", "replace"))
    if name.endswith((".html", ".md", ".log", ".txt")):
        text = raw.decode("utf-8", "replace")
        if name == "bench.html":  # its figures plot speed too; bench.json has every number
            text = re.sub(r"<svg.*?</svg>", "SVG", text, flags=re.S)
        return masked_text(text)
    return raw


def files(root):
    out = set()
    for d, _, fs in os.walk(root):
        for f in fs:
            out.add(os.path.relpath(os.path.join(d, f), root))
    return out


def main():
    old, new = sys.argv[1], sys.argv[2]
    a, b = files(old), files(new)
    problems = [f"only in {old}: {f}" for f in sorted(a - b)] + [f"only in {new}: {f}" for f in sorted(b - a)]
    for f in sorted(a & b):
        if content(os.path.join(old, f)) != content(os.path.join(new, f)):
            problems.append(f"differs: {f}")
    for p in problems:
        print(p)
    print(f"{len(a & b)} files compared, {len(problems)} difference(s)")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
