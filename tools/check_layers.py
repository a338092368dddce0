#!/usr/bin/env python3
"""Checks that no target depends on one above it in the tree's layering, from the link graph CMake
itself computed (its file API, codemodel v2, which the top CMakeLists.txt asks for).

    tools/check_layers.py BUILD_DIR          exit 0: clean; 1: violations (listed); 2: no reply

Each target gets the layer of the folder its CMakeLists.txt is in (the longest prefix in LAYERS
below). A library may depend only on libraries of a lower layer, or of its own folder, and on no
executable. Executables, tests and benchmarks may link any library (and be built after other
executables they run). Targets outside the
tree (Fast DDS, Eigen, GTest, ...) are not CMake targets of this project and are not checked.
The same graph as a picture: `cmake --graphviz=deps.dot BUILD_DIR` (README.md, "Layers")."""
import json
import subprocess
import sys
from pathlib import Path

# (folder, layer): lower layers know nothing of higher ones.
LAYERS = [
    ("", 0),  # the top-level interface targets (build options)
    ("cmake", 0),
    ("services/model", 1),
    ("services/gate", 1.2),  # on the model's Command
    ("services/config", 1.5),  # YAML over the model's types
    ("services/app", 1),
    ("services/security", 1),  # OpenSSL only: the DDS Security properties and their check
    ("services/loop", 1.6),  # the executor's percentiles are metrics'
    ("services/metrics", 1.5),
    ("serial_bridge/protocol", 1),
    ("plant_server/core", 2),
    ("controller/core", 2),
    ("serial_bridge", 2),  # the board's C core and the serial link (the processes are below)
    ("serial_bridge/board", 2.5),  # the board's constant table, from controller/core's params
    ("firmware", 2.6),  # the PIC firmware's constant table (over the board's C core), the line
    ("plant_server/config", 3),
    ("controller/config", 3),
    ("idl", 3),
    ("services/codec", 3.5),
    ("services/dds", 4),
    ("plant_server/codec", 4),
    ("scenario", 5),
    ("sim", 6),
    ("recorder/mcap", 6),
    ("recorder", 7),
    ("launcher", 8),
    ("latency", 8),
    ("plant_server", 9),
    ("controller", 9),
    ("bench", 10),
    ("tests", 10),
]
# Libraries only some folders may use: the in-process runner sits beside the processes, not
# below them (they read their scenario through scenario/, never through sim/).
RESTRICTED = {"wmr_sim": {"sim", "bench"}}
LIBRARY_TYPES = {"STATIC_LIBRARY", "SHARED_LIBRARY", "OBJECT_LIBRARY", "INTERFACE_LIBRARY",
                 "MODULE_LIBRARY"}


def layer_of(source_dir):
    best = None
    for folder, layer in LAYERS:
        if source_dir == folder or source_dir.startswith(folder + "/") or folder == "":
            if best is None or len(folder) > len(best[0]):
                best = (folder, layer)
    return best


def load(build):
    reply = build / ".cmake" / "api" / "v1" / "reply"
    index = sorted(reply.glob("index-*.json")) if reply.is_dir() else []
    if not index:
        # The query is written while configuring, after CMake looked for queries: one more
        # generate step answers it (it changes no build setting).
        subprocess.run(["cmake", str(build)], check=False, stdout=subprocess.DEVNULL)
        index = sorted(reply.glob("index-*.json")) if reply.is_dir() else []
    if not index:
        print(f"no CMake file-API reply in {reply}: configure {build} again "
              f"(the top CMakeLists.txt writes the query)", file=sys.stderr)
        sys.exit(2)
    idx = json.loads(index[-1].read_text())
    model_file = next(r["jsonFile"] for r in idx["objects"] if r["kind"] == "codemodel")
    model = json.loads((reply / model_file).read_text())
    targets = {}
    for t in model["configurations"][0]["targets"]:
        d = json.loads((reply / t["jsonFile"]).read_text())
        targets[d["id"]] = d
    return targets


def main():
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    targets = load(Path(sys.argv[1]).resolve())
    violations = []
    checked = 0
    for t in targets.values():
        src = t["paths"]["source"]
        src = "" if src == "." else src
        folder, layer = layer_of(src)
        is_lib = t["type"] in LIBRARY_TYPES
        for dep in t.get("dependencies", []):
            d = targets.get(dep["id"])
            if d is None or d["type"] == "UTILITY":
                continue
            checked += 1
            dsrc = d["paths"]["source"]
            dsrc = "" if dsrc == "." else dsrc
            dfolder, dlayer = layer_of(dsrc)
            allowed = RESTRICTED.get(d["name"])
            if allowed is not None and folder not in allowed:
                violations.append(f"{t['name']} ({src}) depends on {d['name']}, which only "
                                  f"{', '.join(sorted(allowed))} may use")
            elif d["type"] == "EXECUTABLE" and is_lib:
                violations.append(f"{t['name']} ({src}) depends on the executable {d['name']}")
            elif is_lib and dlayer >= layer and dfolder != folder and not (
                    dsrc == src or dsrc.startswith(src + "/")):
                violations.append(f"{t['name']} ({src}, layer {layer}) depends on {d['name']} "
                                  f"({dsrc}, layer {dlayer}): not below it")
    for v in violations:
        print("LAYER VIOLATION:", v)
    print(f"{len(targets)} targets, {checked} dependencies checked, {len(violations)} violations")
    return 1 if violations else 0


if __name__ == "__main__":
    sys.exit(main())
