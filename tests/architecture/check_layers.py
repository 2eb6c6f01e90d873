#!/usr/bin/env python3
"""The architecture's rules (docs/architecture.md), checked on the sources:

- core/ is layers, lowest first: base, io, geometry, data, plugin_host,
  problem, fit, outputs, jobs. A file may include headers of its own layer
  and the layers below it, and the SDK (incal/...), nothing above.
- plugins/ see the SDK alone (and their own folder's headers).
- every source in core sits beside a header of its name, and every header
  beside a source of its name, but for the header-only ones listed here.

  python3 tests/architecture/check_layers.py [SOURCE_DIR]
Prints each violation; exits 1 when there is one."""
import os
import re
import sys

LAYERS = ["base", "io", "geometry", "data", "plugin_host", "problem", "fit", "outputs", "certificate", "history", "jobs", "export"]
HEADER_ONLY = {"base/errors.h", "base/enum_names.h", "base/parallel_for.h", "plugin_host/temperature_terms.h",
               "io/writeback_starter.h"}
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.dirname(os.path.dirname(
        os.path.abspath(__file__))))
    problems = []
    for rank, layer in enumerate(LAYERS):
        folder = os.path.join(root, "core", layer)
        names = sorted(os.listdir(folder))
        for name in names:
            path = os.path.join(folder, name)
            for inc in INCLUDE.findall(open(path, encoding="utf-8").read()):
                top = inc.split("/")[0]
                if top == "incal" or "/" not in inc:
                    continue  # the SDK, the generated version, or a standard-library-like name
                if top not in LAYERS:
                    problems.append(f"core/{layer}/{name}: includes {inc}, which is in no layer")
                elif LAYERS.index(top) > rank:
                    problems.append(f"core/{layer}/{name}: includes {inc}, of layer {top} above {layer}")
            stem, ext = os.path.splitext(name)
            other = stem + (".h" if ext == ".cc" else ".cc")
            if ext in (".cc", ".h") and other not in names and f"{layer}/{name}" not in HEADER_ONLY:
                problems.append(f"core/{layer}/{name}: no {other} beside it")
    for d, _, files in os.walk(os.path.join(root, "plugins")):
        for name in files:
            if not name.endswith((".cc", ".h")):
                continue
            path = os.path.join(d, name)
            for inc in INCLUDE.findall(open(path, encoding="utf-8").read()):
                top = inc.split("/")[0]
                if top in LAYERS:
                    problems.append(f"{os.path.relpath(path, root)}: includes {inc}; a plugin sees the SDK alone")
    for p in problems:
        print(p)
    print(f"architecture: {len(problems)} violation(s)")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
