#!/usr/bin/env python3
"""Checks the include graph against the layers of docs/architecture.md: a module (a folder
of src/ and include/voxscene/) may include its own files and those of lower layers only.
Prints each include that goes up or sideways and exits 1 if there is one.
  scripts/check_layers.py [REPO (default: the repository of this script)]"""
import pathlib
import re
import sys

# Lowest first; modules of one layer do not include each other.
LAYERS = [
    ["util"],                       # errors, limits, checksums, threads, devices
    ["geometry"],                   # boxes, meshes, polygons
    ["scene"],                      # a room's objects and structure
    ["io"],                         # every file format (and config.h, read from JSON)
    ["assets", "voxel", "layout"],  # the CAD database; grids, voxelisers, distance transforms; anchor boxes
    ["render", "blocks", "synth"],  # pictures; local blocks; synthetic scenes and noise
    ["retrieve", "model"],          # CAD retrieval, fit, settle; the VQ-VAE and the LDM
    ["eval", "train", "physics"],   # the paper's metrics; trainers and their evaluation; MuJoCo
    ["generate"],                   # sequential generation and the generate job
    ["demo", "report"],             # the demo job; the HTML report
    ["cli"],                        # the voxscene binary
]
RANK = {m: i for i, layer in enumerate(LAYERS) for m in layer}
# Top-level headers of include/voxscene/.
TOP = {"error.h": "util", "config.h": "io"}
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)


def module_of_include(name):
    parts = name.split("/")
    if parts[0] == "voxscene":
        parts = parts[1:]
    if len(parts) == 1:
        return TOP.get(parts[0])
    return parts[0] if parts[0] in RANK else None


def module_of_file(repo, path):
    rel = path.relative_to(repo).parts
    if rel[0] == "src":
        return rel[1] if len(rel) > 2 else None
    if rel[:2] == ("include", "voxscene"):
        return rel[2] if len(rel) > 3 else TOP.get(rel[2])
    return None


def main():
    repo = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).resolve().parent.parent)
    bad = []
    files = sorted(list((repo / "src").rglob("*.[ch]pp")) + list((repo / "src").rglob("*.h")) +
                   list((repo / "include").rglob("*.h")))
    for f in files:
        mod = module_of_file(repo, f)
        if mod is None:
            continue
        if mod not in RANK:
            bad.append(f"{f.relative_to(repo)}: module '{mod}' is in no layer (add it to scripts/check_layers.py)")
            continue
        for name in INCLUDE.findall(f.read_text(encoding="utf-8", errors="replace")):
            dep = module_of_include(name)
            if dep is None or dep == mod:
                continue
            if RANK[dep] >= RANK[mod]:
                bad.append(f"{f.relative_to(repo)}: {mod} (layer {RANK[mod]}) includes {name} "
                           f"({dep}, layer {RANK[dep]})")
    for line in bad:
        print(line)
    print(f"check_layers: {len(files)} files, {len(bad)} include(s) against the layers")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
