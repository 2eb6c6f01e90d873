#!/usr/bin/env python3
"""The documentation check (docs/contributing.md): what the docs say, tried.

  python3 scripts/check_docs.py [--build DIR] [--only run|keys|flags] [--root DIR]

1. Runs every block that README.md, docs/*.md, configs/README.md and
   examples/*/README.md mark as runnable, in a scratch folder (links to the
   project's folders and the build), block after block per file:
     <!-- check: run -->                       the next ```sh or ```python block
     <!-- check: run; prints the block below --> the same, and the fenced block
                                                after it must appear in its output
     <!-- check: the block below is PATH -->   the next block is that file, as it is
   A block fails on a non-zero exit or a missing output.
2. Compares the keys of every shipped config (the commented ones too) with the
   keys their reference documents, both ways.
3. Compares the flags of every command's --help with docs/cli.md, both ways.
Prints every mismatch; exits 1 when there is one.
"""
import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile

import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
LINKED = ["configs", "data", "examples", "benchmarks", "scripts", "python", "docs", "cmake", "core", "plugins",
          "cli", "tests", "CMakeLists.txt", "README.md"]
MARKER = re.compile(r"<!--\s*check:\s*(.*?)\s*-->")
FENCE = re.compile(r"^(\s*)```(\w*)\s*$")
problems = []


def problem(where, what):
    problems.append(f"{where}: {what}")


# ---------------------------------------------------------------- markdown


def fenced_blocks(lines, start):
    """(language, text, first line, line after) of each fenced block from `start`."""
    i = start
    while i < len(lines):
        m = FENCE.match(lines[i])
        if not m:
            i += 1
            continue
        indent, language = len(m.group(1)), m.group(2)
        body, j = [], i + 1
        while j < len(lines) and not FENCE.match(lines[j]):
            body.append(lines[j][indent:] if lines[j][:indent].strip() == "" else lines[j])
            j += 1
        yield language, "\n".join(body) + "\n", i + 1, j + 1
        i = j + 1


def next_block(lines, start):
    return next(fenced_blocks(lines, start), None)


def markdown_files():
    files = [os.path.join(ROOT, "README.md"), os.path.join(ROOT, "configs", "README.md")]
    files += sorted(os.path.join(ROOT, "docs", f) for f in os.listdir(os.path.join(ROOT, "docs")) if f.endswith(".md"))
    for d in sorted(os.listdir(os.path.join(ROOT, "examples"))):
        readme = os.path.join(ROOT, "examples", d, "README.md")
        if os.path.exists(readme):
            files.append(readme)
    return files


# ---------------------------------------------------------------- 1. runnable blocks


def scratch_folder(build):
    d = tempfile.mkdtemp(prefix="incal-docs-")
    for name in LINKED:
        os.symlink(os.path.join(ROOT, name), os.path.join(d, name))
    os.symlink(os.path.abspath(build), os.path.join(d, "build"))
    return d


def run_block(language, text, cwd, build):
    env = dict(os.environ, PYTHONPATH=os.path.join(os.path.abspath(build), "python"), MPLBACKEND="Agg")
    if language in ("sh", "bash", "console"):
        command = ["bash", "-euo", "pipefail", "-c", text]
    elif language == "python":
        command = ["/usr/bin/python3", "-c", text]
    else:
        return None, f"cannot run a ```{language} block"
    try:
        r = subprocess.run(command, cwd=cwd, env=env, capture_output=True, text=True, timeout=900)
    except subprocess.TimeoutExpired:
        return None, "did not finish in 900 s"
    return r, None


def contains_lines(output, expected):
    out = [l.rstrip() for l in output.splitlines()]
    want = [l.rstrip() for l in expected.strip("\n").splitlines()]
    return any(out[i:i + len(want)] == want for i in range(len(out) - len(want) + 1))


def check_runnable(build):
    ran = 0
    for path in markdown_files():
        lines = open(path, encoding="utf-8").read().splitlines()
        rel = os.path.relpath(path, ROOT)
        scratch = None
        for n, line in enumerate(lines):
            m = MARKER.fullmatch(line.strip())  # alone on its line: not one quoted in prose
            if not m:
                continue
            what = m.group(1)
            block = next_block(lines, n + 1)
            if block is None:
                problem(f"{rel}:{n + 1}", f"'{what}' marks no block")
                continue
            language, text, first, after = block
            where = f"{rel}:{first}"
            same = re.fullmatch(r"the block below is (\S+)", what)
            if same:
                target = os.path.join(ROOT, same.group(1))
                if not os.path.exists(target) or open(target, encoding="utf-8").read() != text:
                    problem(where, f"the block is not {same.group(1)} as it is")
                continue
            if what not in ("run", "run; prints the block below"):
                problem(f"{rel}:{n + 1}", f"unknown marker '{what}'")
                continue
            if scratch is None:
                scratch = scratch_folder(build)
            r, error = run_block(language, text, scratch, build)
            ran += 1
            if error:
                problem(where, error)
                continue
            output = r.stdout + r.stderr
            if r.returncode != 0:
                problem(where, f"exit {r.returncode}:\n{indent(output[-3000:])}")
                continue
            if what.startswith("run; prints"):
                expected = next_block(lines, after)
                if expected is None:
                    problem(where, "no block follows to compare the output with")
                elif not contains_lines(output, expected[1]):
                    problem(f"{rel}:{expected[2]}", "the quoted output is not what the block above prints; it "
                            f"prints:\n{indent(output[-3000:])}")
        if scratch:
            shutil.rmtree(scratch, ignore_errors=True)
    return ran


def indent(text):
    return "\n".join("    " + l for l in text.rstrip().splitlines())


# ---------------------------------------------------------------- 2. config keys

KEY_LINE = re.compile(r"([A-Za-z_][A-Za-z0-9_]*)\s*:(?:\s+(.*))?$")


def flow_keys(value, prefix, out):
    """Keys of a YAML flow value (a map, or a list of maps), each prefixed."""
    try:
        v = yaml.safe_load(value)
    except yaml.YAMLError:
        return
    items = v if isinstance(v, list) else [v]
    for item in items:
        if isinstance(item, dict):
            for k, sub in item.items():
                if not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", str(k)):
                    continue  # `{...}`: a placeholder in a documented example
                key = f"{prefix}.{k}" if prefix else str(k)
                out.add(key)
                if isinstance(sub, (dict, list)):
                    flow_keys(yaml.safe_dump(sub, default_flow_style=True), key, out)


def yaml_keys(text):
    """Every dotted key of a YAML config, the commented-out ones too: a
    comment line `#   key: value` is read as a key at the indentation of
    its text (the column of '#' plus the spaces after it, less one)."""
    keys, stack = set(), []  # stack of (indentation, dotted path)
    for raw in text.splitlines():
        if not raw.strip():
            continue
        lead = len(raw) - len(raw.lstrip(" "))
        body = raw[lead:]
        indentation = lead
        if body.startswith("#"):
            after = body[1:]
            spaces = len(after) - len(after.lstrip(" "))
            body = after.lstrip(" ")
            indentation = lead + max(spaces - 1, 0)
        item = body.startswith("- ")
        if item:
            body = body[2:].lstrip()
            indentation += 2
        while stack and stack[-1][0] >= indentation:
            stack.pop()
        parent = stack[-1][1] if stack else ""
        if item and body.startswith("{"):
            flow_keys(re.split(r"\s+#", body)[0], parent, keys)
            continue
        m = KEY_LINE.match(body)
        if not m:
            continue
        key = f"{parent}.{m.group(1)}" if parent else m.group(1)
        value = re.split(r"(?:^|\s)#", m.group(2) or "")[0].strip()
        keys.add(key)
        if not value:
            stack.append((indentation, key))
        elif value[0] in "{[":
            flow_keys(value, key, keys)
    return keys


def section(lines, title):
    """The lines of a markdown section whose heading starts with `title`, to the next heading of
    its level or above."""
    out, level = [], None
    for line in lines:
        m = re.match(r"^(#+)\s+(.*)", line)
        if m and level is not None and len(m.group(1)) <= level:
            break
        if m and level is None and m.group(2).startswith(title):
            level = len(m.group(1))
            continue
        if level is not None:
            out.append(line)
    return out


def table_keys(lines):
    """{key: the row's text} of the markdown tables in `lines`: the first cell's backticked keys.
    `.type` after `tool.serial` is `tool.type`; a table under a heading that is a backticked key
    holds that key's subkeys."""
    keys, prefix = {}, ""
    for line in lines:
        h = re.match(r"^#+\s+`([^`]+)`\s*$", line)
        if h:
            prefix = h.group(1) + "."
            continue
        if not line.startswith("|") or re.match(r"^\|\s*-", line):
            continue
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if cells[0] in ("key", "column", "command"):
            continue
        last = ""
        for token in re.findall(r"`([^`]+)`", cells[0]):
            if token.startswith(".") and last:
                token = last.rsplit(".", 1)[0] + token
            last = token
            keys[prefix + token] = line
    return keys


def documented(key, docs, free):
    if key in docs or any(key == f or key.startswith(f + ".") for f in free):
        return True
    if any(d.startswith(key + ".") for d in docs):  # a section, by its keys
        return True
    parts = key.split(".")
    for n in range(len(parts) - 1, 0, -1):
        parent = ".".join(parts[:n])
        if parent in docs:
            return re.search(r"\b" + re.escape(parts[n]) + r"\b", docs[parent]) is not None
    return False


def check_kind(kind, configs, docs, free, primary, docs_name):
    """Every key of `configs` is in `docs`; every key of `docs` is in `primary` (which shows them all)."""
    for path in configs:
        for key in sorted(yaml_keys(open(os.path.join(ROOT, path), encoding="utf-8").read())):
            if not documented(key, docs, free):
                problem(path, f"{kind} config key '{key}' is not in {docs_name}")
    shown = yaml_keys(open(os.path.join(ROOT, primary), encoding="utf-8").read())
    for key in sorted(docs):
        if key not in shown and not any(s.startswith(key + ".") for s in shown):
            problem(docs_name, f"{kind} config key '{key}' is not shown in {primary}")


def config_kind(path):
    top = set(yaml_keys(open(os.path.join(ROOT, path), encoding="utf-8").read()))
    top = {k for k in top if "." not in k}
    if "scenarios" in top:
        return "bench"
    if "base" in top:
        return "batch" if "datasets" in top and "variants" not in top and "grid" not in top else "compare"
    if "schedule" in top or "seed" in top or "truth" in top:
        return "simulate"
    if "stand" in top and "target" in top:
        return "design"
    return "fit"


def yaml_block_keys(path, title):
    lines = open(os.path.join(ROOT, path), encoding="utf-8").read().splitlines()
    keys = {}
    for language, text, _, _ in fenced_blocks(section(lines, title), 0):
        if language == "yaml":
            for k in yaml_keys(text):
                keys[k] = text
    if not keys:
        problem(path, f"no yaml block under '{title}'")
    return keys


def check_keys():
    configs = [os.path.join("configs", f) for f in sorted(os.listdir(os.path.join(ROOT, "configs")))
               if f.endswith(".yaml")] + ["benchmarks/suite.yaml"]
    by_kind = {}
    for c in configs:
        by_kind.setdefault(config_kind(c), []).append(c)
    formats = open(os.path.join(ROOT, "docs", "formats.md"), encoding="utf-8").read().splitlines()
    fit_docs = table_keys(section(formats, "Fit config"))
    check_kind("fit", by_kind.get("fit", []), fit_docs,
               ["dataset.columns", "model.options", "solver.options", "solver.bounds"], "configs/fit.yaml",
               "docs/formats.md")
    check_kind("simulate", by_kind.get("simulate", []), table_keys(section(formats, "Simulate config")),
               ["model.options", "truth.values"], "configs/simulate.yaml", "docs/formats.md")
    check_kind("compare", by_kind.get("compare", []), yaml_block_keys("docs/compare.md", "Config"),
               ["variants.set", "grid"], "configs/compare.yaml", "docs/compare.md")
    check_kind("design", by_kind.get("design", []), yaml_block_keys("docs/design.md", "Config"),
               ["model.options", "target.sigmas"], "configs/design.yaml", "docs/design.md")
    check_kind("batch", by_kind.get("batch", []), yaml_block_keys("docs/batch.md", "Config"), [],
               "configs/batch.yaml", "docs/batch.md")
    check_kind("bench", by_kind.get("bench", []), yaml_block_keys("docs/bench.md", "A suite"),
               ["contestants.model", "contestants.solver", "contestants.objective", "scenarios.simulate",
                "scenarios.fit", "scenarios.baseline"], "benchmarks/suite.yaml", "docs/bench.md")


# ---------------------------------------------------------------- 3. flags

GLOBAL_FLAGS = {"--help", "--plugin-path"}  # docs/cli.md: every command takes them


def check_flags(build):
    incal = os.path.join(build, "bin", "incal")
    cli = open(os.path.join(ROOT, "docs", "cli.md"), encoding="utf-8").read()
    block = next_block(cli.splitlines(), 0)[1]
    documented_flags, command = {}, None
    for line in block.splitlines():
        m = re.match(r"^incal (\w+)", line)
        if m:
            command = m.group(1)
        if command:
            documented_flags.setdefault(command, set()).update(re.findall(r"--[a-z][a-z-]*", line))
    for command, flags in documented_flags.items():
        r = subprocess.run([incal, command, "--help"], capture_output=True, text=True)
        if r.returncode != 0:
            problem("docs/cli.md", f"incal {command} --help exits {r.returncode}")
            continue
        helped = set(re.findall(r"--[a-z][a-z-]*", r.stdout))
        for f in sorted(helped - flags - GLOBAL_FLAGS):
            problem("docs/cli.md", f"incal {command}: {f} is in --help but not here")
        for f in sorted(flags - helped - GLOBAL_FLAGS):
            problem("docs/cli.md", f"incal {command}: {f} is here but not in --help")


def main():
    global ROOT
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--build", default=os.path.join(ROOT, "build"))
    parser.add_argument("--only", choices=["run", "keys", "flags"])
    parser.add_argument("--root", help="the project to check (default: this script's); for its own test")
    args = parser.parse_args()
    if args.root:
        ROOT = os.path.abspath(args.root)
    ran = 0
    if args.only in (None, "keys"):
        check_keys()
    if args.only in (None, "flags"):
        check_flags(args.build)
    if args.only in (None, "run"):
        ran = check_runnable(args.build)
    for p in problems:
        print("check_docs: " + p, file=sys.stderr)
    print(f"check_docs: {ran} runnable blocks, {len(problems)} problem(s)")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
