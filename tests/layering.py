"""The layering rule (ARCHITECTURE.md), checked on `cargo metadata`'s resolved graph.

usage: layering.py METADATA.json

Every workspace crate belongs to the layer of its folder; a crate's normal dependencies (not
dev or build) may be only the workspace crates of the layers its layer may use, and, for the
core, wire and views layers, only the external crates allow-listed below. The whole normal
dependency closure of a core or views crate must hold no crate of a layer it may not use and no
I/O or middleware crate (the views may build JSON). Exits 1 naming every crate and dependency that breaks the rule.
"""

import json
import sys

# layer: (folder prefixes, layers it may depend on)
LAYERS = {
    "core": (("core/",), {"core"}),
    "wire": (("msgs",), set()),
    "views": (("views",), {"core", "wire"}),
    "adapters": (("adapters/",), {"core", "wire", "views", "adapters"}),
    "nodes": (("world_node", "lander_node", "mothership_node"), {"core", "wire", "views", "adapters"}),
    "tools": (("tools",), {"core", "wire", "views", "adapters"}),
    "tests": (("tests",), {"core", "wire", "views", "adapters", "nodes", "tools"}),
}
# the only external crates a pure layer may name (pure computation: no I/O, clock or network)
EXTERNAL = {
    "core": {"thiserror", "rayon", "nalgebra", "parry3d-f64", "rand", "rand_chacha", "serde", "toml", "serde_path_to_error"},
    # sha2: the ROS 2 type hashes (REP-2011) of the message definitions
    "wire": {"serde", "cdr-encoding", "thiserror", "byteorder", "serde_bytes", "sha2"},
    # the views build JSON values (summary.json) but write nothing
    # and nalgebra: frames (odometry's twist in the body's axes); regex: the entity name filter
    # of simulation_interfaces' GetEntities
    "views": {"thiserror", "serde_json", "nalgebra", "regex"},
}
# never anywhere in a core crate's closure
IO_CRATES = {
    "ros2-client", "rustdds", "mcap", "tokio", "mio", "socket2", "futures", "async-io", "openssl",
    "tracing-subscriber", "indicatif", "clap", "plotters", "serde_json", "chrono", "tempfile",
}


def main():
    meta = json.load(open(sys.argv[1]))
    root = meta["workspace_root"].rstrip("/") + "/"
    members = set(meta["workspace_members"])
    pkgs = {p["id"]: p for p in meta["packages"]}
    layer_of, problems = {}, []
    for pid in members:
        rel = pkgs[pid]["manifest_path"][len(root):].rsplit("/Cargo.toml", 1)[0]
        found = [name for name, (prefixes, _) in LAYERS.items() if any(rel == p.rstrip("/") or rel.startswith(p) for p in prefixes)]
        if len(found) != 1:
            problems.append(f"{pkgs[pid]['name']} ({rel}): in no layer of tests/layering.py")
            continue
        layer_of[pid] = found[0]
    nodes = {n["id"]: n for n in meta["resolve"]["nodes"]}

    def normal_deps(pid):
        for d in nodes[pid]["deps"]:
            if any(k["kind"] is None for k in d["dep_kinds"]):
                yield d["pkg"]

    for pid, layer in sorted(layer_of.items(), key=lambda kv: pkgs[kv[0]]["name"]):
        name = pkgs[pid]["name"]
        allowed = LAYERS[layer][1]
        for dep in normal_deps(pid):
            dname = pkgs[dep]["name"]
            if dep in members:
                dlayer = layer_of.get(dep)
                if dlayer is not None and dlayer not in allowed and not (dlayer == layer and layer == "core"):
                    problems.append(f"{layer} crate {name} depends on {dlayer} crate {dname}")
            elif layer in EXTERNAL and dname not in EXTERNAL[layer]:
                problems.append(f"{layer} crate {name} depends on {dname}, not on the {layer} layer's allow-list")
        if layer in ("core", "views"):
            seen, todo = set(), [pid]
            while todo:
                for dep in normal_deps(todo.pop()):
                    if dep not in seen:
                        seen.add(dep)
                        todo.append(dep)
            for dep in sorted(seen, key=lambda d: pkgs[d]["name"]):
                dname = pkgs[dep]["name"]
                if dep in members and layer_of.get(dep) not in LAYERS[layer][1] | {layer}:
                    problems.append(f"{layer} crate {name} depends, through its dependencies, on {layer_of.get(dep)} crate {dname}")
                elif dname in IO_CRATES - EXTERNAL[layer]:
                    problems.append(f"{layer} crate {name} depends, through its dependencies, on {dname} (I/O or middleware)")
    for p in problems:
        print(f"layering: {p}", file=sys.stderr)
    if problems:
        sys.exit(1)
    counts = {}
    for layer in layer_of.values():
        counts[layer] = counts.get(layer, 0) + 1
    print("layering: ok (" + ", ".join(f"{counts.get(l, 0)} {l}" for l in LAYERS) + " crates)")


if __name__ == "__main__":
    main()
