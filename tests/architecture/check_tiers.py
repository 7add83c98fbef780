#!/usr/bin/env python3
"""The tiers of docs/architecture.md, checked on the build.

Usage: check_tiers.py BUILD_DIR

Links (BUILD_DIR/target_dependencies.txt, written by CMake) and includes
(the headers every object file was compiled from, `ninja -t deps`):
  - algorithms and cores link and include nothing of DDS (Fast DDS, Fast CDR,
    the generated topic types, the topic catalog, the message conversions);
  - neither core links or includes the other; the corner service links no
    supervisor code and the supervisor no corner code;
  - the message conversions link no core;
  - protobuf in the algorithms and cores: the targets that still use it are
    listed below and may only shrink (a target that no longer needs it
    must leave the list, a new one may not join it);
  - the adapters turn the configuration and the snapshot files into the
    plain structs: protobuf is their business, DDS is not.
"""

import re
import subprocess
import sys

ALGORITHMS = ["suspension_bus", "suspension_files", "suspension_mcap", "suspension_dynamics", "suspension_estimation",
              "suspension_control", "suspension_diagnosis"]
CORES = ["suspension_corner_core", "suspension_supervisor_core"]
ADAPTERS = ["suspension_vehicle_params", "suspension_estimation_config", "suspension_control_config",
            "suspension_corner_snapshot"]
PLAIN = ALGORITHMS + ["suspension_interfaces"] + CORES
DDS_LIBRARIES = {"fastrtps", "fastcdr", "fastdds", "suspension_dds", "suspension_dds_types", "suspension_topics",
                 "suspension_messages", "suspension_sim_dds"}
DDS_HEADERS = re.compile(r"/(fastdds|fastrtps|fastcdr|suspension_dds)/")
PROTOBUF_HEADERS = re.compile(r"(\.pb\.h$|/google/protobuf/)")
PROTOBUF_LIBRARIES = {"protobuf::libprotobuf", "suspension_proto"}
# Issue 24: the configuration (and the snapshots, the fault types) still
# reach these as protobuf types. Shrink this list; never grow it.
STILL_ON_PROTOBUF = {"suspension_diagnosis", "suspension_interfaces", "suspension_corner_core",
                     "suspension_supervisor_core"}
FORBIDDEN_LINKS = {
    "suspension_corner_core": {"suspension_supervisor_core"},
    "suspension_supervisor_core": {"suspension_corner_core"},
    "suspension_interfaces": {"suspension_corner_core", "suspension_supervisor_core"},
    "suspension_messages": {"suspension_corner_core", "suspension_supervisor_core"},
    "suspension_corner_node": {"suspension_supervisor_core", "suspension_supervisor_node"},
    "suspension-corner": {"suspension_supervisor_core", "suspension_supervisor_node"},
    "suspension_supervisor_node": {"suspension_corner_core", "suspension_corner_node"},
    "suspension-supervisor": {"suspension_corner_core", "suspension_corner_node"},
}
FORBIDDEN_INCLUDES = {
    "suspension_corner_core": re.compile(r"/services/supervisor/"),
    "suspension_supervisor_core": re.compile(r"/services/corner/"),
}


def links(build):
    out = {}
    with open(f"{build}/target_dependencies.txt") as f:
        for line in f:
            name, _, deps = line.partition(":")
            out[name.strip()] = set(deps.split())
    return out


def includes(build):
    """object file -> headers, from ninja's dependency log."""
    text = subprocess.run(["ninja", "-C", build, "-t", "deps"], check=True, capture_output=True, text=True).stdout
    out, current = {}, None
    for line in text.splitlines():
        if line and not line.startswith(" "):
            current = line.split(":")[0]
            out[current] = []
        elif line.strip() and current:
            out[current].append(line.strip())
    return out


def main():
    build = sys.argv[1]
    problems = []
    linked = links(build)
    for target in PLAIN + ADAPTERS:
        if target not in linked:
            problems.append(f"{target}: not in target_dependencies.txt")
            continue
        for dep in sorted(linked[target] & DDS_LIBRARIES):
            problems.append(f"{target} links {dep} (DDS): algorithms and cores must not")
        if target in ADAPTERS:
            continue
        on_protobuf = bool(linked[target] & PROTOBUF_LIBRARIES)
        if on_protobuf and target not in STILL_ON_PROTOBUF:
            problems.append(f"{target} links protobuf: algorithms and cores take plain parameter structs")
        if not on_protobuf and target in STILL_ON_PROTOBUF:
            problems.append(f"{target} no longer links protobuf: remove it from STILL_ON_PROTOBUF")
    for target, forbidden in FORBIDDEN_LINKS.items():
        for dep in sorted(linked.get(target, set()) & forbidden):
            problems.append(f"{target} links {dep}")
    objects = includes(build)
    checked = 0
    for target in PLAIN + ADAPTERS:
        marker = f"CMakeFiles/{target}.dir/"
        for obj, headers in objects.items():
            if marker not in obj:
                continue
            checked += 1
            for header in headers:
                if DDS_HEADERS.search(header):
                    problems.append(f"{obj} includes {header} (DDS)")
                if target in PLAIN and target not in STILL_ON_PROTOBUF and PROTOBUF_HEADERS.search(header):
                    problems.append(f"{obj} includes {header} (protobuf)")
                pattern = FORBIDDEN_INCLUDES.get(target)
                if pattern and pattern.search(header):
                    problems.append(f"{obj} includes {header} (the other core)")
    if checked == 0:
        problems.append("no object file of the algorithm and core targets found in the ninja log")
    for p in problems:
        print(p)
    print(f"{len(linked)} targets and {checked} object files checked, {len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
